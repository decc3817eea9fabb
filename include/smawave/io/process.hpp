#pragma once
// Child processes without a shell. Every program smawave starts (the plotting scripts) is
// started by posix_spawn with an argv array: no word of a path or a case name is ever parsed by
// a shell, so quotes, ';', '$()' or spaces in them are only characters.
#include <string>
#include <vector>

namespace smawave::io {

struct ProcessResult {
  bool started = false;    // false: the program could not be started (see output)
  int exit_code = -1;      // exit status when it exited normally, else -1
  int signal = 0;          // the signal that ended it, else 0
  bool timed_out = false;  // killed (SIGKILL) after timeout_s
  std::string output;      // stdout, and stderr too unless separate_stderr (at most max_output bytes)
  std::string errors;      // stderr when separate_stderr
  double wall_s = 0.0;
  bool ok() const noexcept { return started && exit_code == 0 && signal == 0 && !timed_out; }
};

// Run argv[0] (looked up in PATH when it has no '/') with argv, stdin from /dev/null, stdout
// and stderr captured. timeout_s <= 0: no timeout. Never throws for the child's failure.
ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s = 0.0,
                          std::size_t max_output = 1 << 20, bool separate_stderr = false);

}  // namespace smawave::io
