#pragma once
// Measured speeds that cannot be right. A wave of an MPM or MOL run is marked unresolved
// (Wave::resolved = false, with the reason) when its speed lies outside the range of the
// scene's characteristic speeds, (0, C_max] with C_max = sqrt(max(E_A, E_M) / rho) and a margin
// of kSpeedMargin, or when it was measured over fewer than kMinTravelCells cells of travel.
// The speed stays in the table, so a user sees what was measured and why it is not trusted.
#include <vector>

#include "smawave/core/waves.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {

inline constexpr double kSpeedMargin = 0.05;     // 5 % above the largest bar speed
inline constexpr double kMinTravelCells = 10.0;  // cells of travel a front needs to be timed

void flag_unresolved(std::vector<Wave>& waves, const Scene& s);

}  // namespace smawave
