#pragma once
// The one task pool of the project (validate's jobs, the studies' runs): n tasks on `jobs`
// threads (0: all cores), with progress on `term`: a line per finished task and, on a terminal,
// a bar with the tasks running. A task never throws into the pool: run(i) returns its line.
#include <cstdio>
#include <functional>
#include <string>

namespace smawave {

struct TaskPoolOptions {
  std::FILE* term = stdout;  // where the lines go (nullptr: quiet)
  bool bar = true;           // draw the bar (only on a terminal)
  std::string header;        // printed first, with the counts ("<header>: N runs on K threads")
  const char* unit = "runs";
};

// label(i): the task's short name for the bar; run(i): does the task, returns its line.
// Returns the number of threads used.
std::size_t run_task_pool(std::size_t n, int jobs, const std::function<std::string(std::size_t)>& label,
                          const std::function<std::string(std::size_t)>& run, const TaskPoolOptions& opt);

}  // namespace smawave
