#include "smawave/io/process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace smawave::io {

namespace {

// Closes a file descriptor once.
struct Fd {
  int fd = -1;
  ~Fd() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s, std::size_t max_output,
                          bool separate_stderr) {
  ProcessResult res;
  if (argv.empty()) {
    res.output = "no program given";
    return res;
  }
  int p[2];
  if (::pipe2(p, O_CLOEXEC) != 0) {
    res.output = std::string("pipe: ") + std::strerror(errno);
    return res;
  }
  Fd rd{p[0]}, wr{p[1]}, erd, ewr;
  if (separate_stderr) {
    int q[2];
    if (::pipe2(q, O_CLOEXEC) != 0) {
      res.output = std::string("pipe: ") + std::strerror(errno);
      return res;
    }
    erd.fd = q[0];
    ewr.fd = q[1];
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, wr.fd, 1);
  posix_spawn_file_actions_adddup2(&fa, separate_stderr ? ewr.fd : wr.fd, 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  wr.reset();
  ewr.reset();
  if (rc != 0) {
    res.output = "cannot start " + argv[0] + ": " + std::strerror(rc);
    return res;
  }
  res.started = true;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  char buf[4096];
  auto take = [&](int fd, std::string& into) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) return true;
    if (n <= 0) return false;  // EOF: every writer closed
    if (into.size() < max_output)
      into.append(buf, std::min<std::size_t>(static_cast<std::size_t>(n), max_output - into.size()));
    return true;
  };
  bool out_open = true, err_open = erd.fd >= 0;
  while (out_open || err_open) {
    int wait_ms = -1;
    if (timeout_s > 0.0) {
      const double left = timeout_s - elapsed();
      if (left <= 0.0) {
        res.timed_out = true;
        ::kill(pid, SIGKILL);
        break;
      }
      wait_ms = static_cast<int>(left * 1000.0) + 1;
    }
    pollfd pfd[2] = {{out_open ? rd.fd : -1, POLLIN, 0}, {err_open ? erd.fd : -1, POLLIN, 0}};
    const int pr = ::poll(pfd, 2, wait_ms);
    if (pr < 0 && errno != EINTR) break;
    if (pr <= 0) continue;  // EINTR, or the deadline, which is checked at the top
    if (out_open && (pfd[0].revents & (POLLIN | POLLHUP | POLLERR))) out_open = take(rd.fd, res.output);
    if (err_open && (pfd[1].revents & (POLLIN | POLLHUP | POLLERR))) err_open = take(erd.fd, res.errors);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  res.wall_s = elapsed();
  if (WIFEXITED(status)) res.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) res.signal = WTERMSIG(status);
  return res;
}

}  // namespace smawave::io
