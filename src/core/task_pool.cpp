#include "smawave/core/task_pool.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <unistd.h>

namespace smawave {

namespace {

class Bar {
 public:
  Bar(std::FILE* term, bool bar, std::size_t total)
      : term_(term), bar_(bar && term && ::isatty(::fileno(term)) != 0), total_(total) {}
  void start(const std::string& what) {
    std::lock_guard<std::mutex> lock(m_);
    running_.insert(what);
    draw();
  }
  void done(const std::string& what, const std::string& line) {
    std::lock_guard<std::mutex> lock(m_);
    running_.erase(what);
    ++done_;
    if (!term_) return;
    if (bar_) std::fputs("\r\033[K", term_);
    std::fprintf(term_, "%s\n", line.c_str());
    draw();
    std::fflush(term_);
  }
  void finish() {
    std::lock_guard<std::mutex> lock(m_);
    if (bar_) {
      std::fputs("\r\033[K", term_);
      std::fflush(term_);
    }
  }

 private:
  void draw() {
    if (!bar_) return;
    const int width = 30;
    const int fill = total_ ? static_cast<int>(width * done_ / total_) : width;
    std::string names;
    for (const auto& r : running_) names += (names.empty() ? "" : " ") + r;
    if (names.size() > 40) names = names.substr(0, 37) + "...";
    std::fprintf(term_, "\r\033[K[%s%s] %zu/%zu %s", std::string(static_cast<std::size_t>(fill), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - fill), '.').c_str(), done_, total_, names.c_str());
    std::fflush(term_);
  }
  std::FILE* term_;
  bool bar_;
  std::size_t total_, done_ = 0;
  std::set<std::string> running_;
  std::mutex m_;
};

}  // namespace

std::size_t run_task_pool(std::size_t n, int jobs, const std::function<std::string(std::size_t)>& label,
                          const std::function<std::string(std::size_t)>& run, const TaskPoolOptions& opt) {
  if (n == 0) return 0;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t nthreads = std::max<std::size_t>(1, std::min<std::size_t>(jobs > 0 ? static_cast<std::size_t>(jobs) : hw, n));
  if (opt.term && !opt.header.empty()) {
    std::fprintf(opt.term, "%s: %zu %s on %zu thread%s\n", opt.header.c_str(), n, opt.unit, nthreads,
                 nthreads == 1 ? "" : "s");
    std::fflush(opt.term);
  }
  Bar bar(opt.term, opt.bar, n);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      const std::string what = label(i);
      bar.start(what);
      std::string line;
      try {
        line = run(i);
      } catch (const std::exception& e) {  // tasks catch their own failures; this is a safety net
        line = what + ": failed: " + e.what();
      } catch (...) {
        line = what + ": failed: unknown exception";
      }
      bar.done(what, line);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < nthreads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  bar.finish();
  return nthreads;
}

}  // namespace smawave
