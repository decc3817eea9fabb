#include "smawave/analysis/resolution.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "smawave/core/units.hpp"

namespace smawave {

void flag_unresolved(std::vector<Wave>& waves, const Scene& s) {
  const double c_max = units::bar_speed(std::max(s.material.E_A, s.material.E_M), s.rod.density);
  const double h = s.rod.length / std::max(1, s.rod.cells);
  for (auto& w : waves) {
    const double v = std::abs(w.speed);
    const double t_end = w.died_t ? *w.died_t : s.output.end_time;
    const double travel = v * std::max(0.0, t_end - w.born_t);
    if (!(v > 0.0) || v > c_max * (1.0 + kSpeedMargin)) {
      w.resolved = false;
      w.unresolved_reason = fmt::format(
          "{:.0f} m/s is outside the scene's characteristic speeds (0, {:.0f}] m/s: the grid does not resolve this wave",
          v, c_max);
    } else if (travel < kMinTravelCells * h) {
      w.resolved = false;
      w.unresolved_reason = fmt::format("measured over {:.1f} cells of travel (fewer than {:g})", travel / h,
                                        kMinTravelCells);
    }
  }
}

}  // namespace smawave
