#pragma once
// A progress line on a terminal for a long run: simulated time, steps, wall time and the
// estimated time left, rewritten in place at most every 0.5 s, shown only once a run has lasted
// about a second. Off unless the command line turns it on (a terminal on stderr, no --quiet),
// so solvers may report unconditionally: a call when it is off costs one atomic load.
// One run at a time reports (the `run` and `point` subcommands); validate and study keep their
// own per-job progress bar.
namespace smawave::progress {

void enable(bool on) noexcept;
bool enabled() noexcept;
// A solver reports where it is; cheap, rate-limited, never throws.
void report(const char* solver, double t, double t_end, long steps, double step) noexcept;
// End of the run: the line is finished (a newline) if one was shown.
void done() noexcept;

}  // namespace smawave::progress
