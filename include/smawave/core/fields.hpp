#pragma once
// Full fields of a rod run, streamed as the run goes (output.fields; docs/outputs.md).
//
// A rod solver that is handed a FieldSink calls begin() once, before its first step, then
// write() at every snapshot time (t = 0 included), then end() after its last step. It keeps no
// copy of the snapshots: the sink writes each one out (io::Hdf5FieldWriter), so the memory of a
// run does not grow with the number of snapshots. Values are SI (s, m, Pa, -); stage is the
// index of smawave::Stage (0 austenite_elastic, 1 transformation, 2 martensite_elastic,
// 3 plastic, 4 mixed). A sink may throw (a failed write): the solver lets the exception pass.
//
// When: FieldSchedule says which times a solver emits. interval > 0: every multiple of it up to
// the end time (MOL: exactly there, by dense output; MPM: at the end of the first step that
// reaches it, so that the steps are the same with and without fields). interval = 0: every
// step (MPM: every time step; MOL: every CFL step cfl dx / c_max, by dense output).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "smawave/core/sampling.hpp"

namespace smawave {

struct FieldInfo {
  std::string name;  // stress, velocity, strain, eps_tr, eps_p, n, R, stage
  std::string unit;  // SI unit of the values handed to write(): "Pa", "m/s", "1", "stage"
};

struct FieldLayout {
  std::string solver;          // "mol" | "mpm"
  std::string location;        // "cell" (MOL: cell centres) | "particle" (MPM)
  std::size_t points = 0;      // values per field and snapshot
  bool moving = false;         // positions change between snapshots (MPM particles)
  std::size_t snapshots = 0;   // expected number of write() calls (an estimate, for chunking)
  std::vector<FieldInfo> fields;
};

// The fields every rod solver writes, in this order.
inline std::vector<FieldInfo> rod_field_infos() {
  return {{"stress", "Pa"}, {"velocity", "m/s"}, {"strain", "1"}, {"eps_tr", "1"},
          {"eps_p", "1"},   {"n", "1"},          {"R", "Pa"},     {"stage", "stage"}};
}

class FieldSink {
 public:
  virtual ~FieldSink() = default;
  virtual void begin(const FieldLayout& layout) = 0;
  // x: positions (m) of the points (current positions when layout.moving); fields: one span of
  // layout.points values per FieldInfo of the layout, in its order.
  virtual void write(double t, std::span<const double> x,
                     std::span<const std::span<const double>> fields) = 0;
  virtual void end() = 0;
};

// The snapshot times of output.field_interval_ms (see above): due(t) is true once per interval.
class FieldSchedule {
 public:
  FieldSchedule(double interval, double end_time) : dt_(interval), T_(end_time) {}
  bool every_step() const noexcept { return !(dt_ > 0.0); }
  // Times after 0 at which snapshots are due (interval > 0): k * interval, k = 1.., up to T.
  std::vector<double> times() const {
    if (every_step()) return {};
    const std::vector<double> all = uniform_times(dt_, T_);  // the sampling rule (core/sampling.hpp)
    return std::vector<double>(all.begin() + 1, all.end());  // all[0] = 0
  }
  // At the end of a step at time t: is a snapshot due? (every step, or t reached the next time)
  bool due(double t) noexcept {
    if (every_step()) return true;
    if (t < static_cast<double>(next_) * dt_ * (1.0 - 1e-9)) return false;
    while (static_cast<double>(next_) * dt_ <= t * (1.0 + 1e-9)) ++next_;
    return true;
  }

 private:
  double dt_, T_;
  long next_ = 1;
};

}  // namespace smawave
