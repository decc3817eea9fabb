#pragma once
// The error metrics of the studies (workflows/study; the method is in workflows/study.hpp):
//
//   path_error       a point path's stress at the ends of its macro steps against a converged
//                    path's: max_i |sigma_i - sigma_ref(t_i)| / max |sigma_ref|, the reference
//                    linearly interpolated (exact when dt is a multiple of the reference's step)
//   rod_error        a rod run against a reference run of the same scene: arrival =
//                    max over gauges of |t_half - t_half_ref| / max(t_half_ref, 0.02 T), t_half the
//                    first time the gauge reaches half of the reference gauge's first plateau;
//                    profile = int |sigma - sigma_ref| dx / (L max |sigma_ref|) at the last profile
#include <cmath>
#include <limits>
#include <vector>

#include "smawave/core/result.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave::analysis {

// stress[i]: at t = (i + 1) dt. NaN when the reference is empty or has no nonzero stress.
double path_error(const std::vector<double>& stress, double dt, const std::vector<double>& ref_stress, double ref_dt);

struct RodError {
  double arrival = std::numeric_limits<double>::quiet_NaN();
  double profile = std::numeric_limits<double>::quiet_NaN();
  double total() const {  // the larger of the two measured
    if (std::isnan(arrival)) return profile;
    if (std::isnan(profile)) return arrival;
    return std::max(arrival, profile);
  }
};
RodError rod_error(const RodResult& run, const RodResult& ref, const Scene& s);

// First time the series reaches `level` (sign-aware), linearly interpolated; NaN if never.
double first_crossing(const std::vector<double>& t, const std::vector<double>& s, double level);
// Half of the first plateau of a gauge signal: after |s| first exceeds 5 % of its peak, the first
// window (2 % of the record) over which it varies by less than 2 % of the peak.
double half_plateau(const std::vector<double>& s);

}  // namespace smawave::analysis
