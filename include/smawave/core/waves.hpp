#pragma once
// The wave table shared by every rod solver (reference, MPM, MOL): what summary.json holds.
#include <optional>
#include <string>
#include <vector>

namespace smawave {

struct Wave {
  std::string kind;  // austenite_elastic | transformation | martensite_elastic | plastic |
                     // composite | reflected_<one of these>
  double speed = 0.0;           // m/s
  double speed_stderr = 0.0;    // m/s (measured tables: standard error of the fit; exact: 0)
  double stress_ahead = 0.0;    // Pa
  double stress_behind = 0.0;   // Pa
  double born_t = 0.0, born_x = 0.0;  // s, m
  std::optional<double> died_t, died_x;  // s, m: where it is overtaken or absorbed
  int samples = 0;              // fronts fitted (measured tables)
  // Fans (reference): |speed| of the leading and trailing edge; speed is then the mean over
  // the fan weighted by the stress jumps.
  double speed_leading = 0.0, speed_trailing = 0.0;  // m/s (0: not a fan / not known)
  // A measured speed that cannot be right (outside the scene's characteristic speeds, or from
  // too short a travel) is kept but marked (analysis::flag_unresolved) with the reason.
  bool resolved = true;
  std::string unresolved_reason;
};

struct Reflection {
  bool present = false;
  double incident = 0.0;              // Pa, incident stress
  double reflected_increment = 0.0;   // Pa, stress at the wall after reflection minus incident
  double eq72b = 0.0;                 // Pa, paper eq. (72b) with A_x -> inf: sigma_I
  double eq74 = 0.0;                  // Pa, paper eq. (74) with A_x -> inf: (C2/C1) sigma_I
  double t = 0.0;                     // s, time at which the increment was read
};

}  // namespace smawave
