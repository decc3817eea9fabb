#pragma once
// Helpers shared by the calibrate layer's sources (private).
#include <string>
#include <vector>

#include "smawave/calibrate/calibrate.hpp"

namespace smawave::calibrate::detail {

// A stage of a backbone: its middle strain and half its strain span.
struct StageMid {
  Stage stage;
  double eps = 0.0, half_width = 0.0;
};
std::vector<StageMid> stage_mids(const reference::Curve& c);
// The strain half-step of the tangent at a stage's middle (a quarter of its half span).
double char_half_width(const StageMid& m);
// Linear interpolation of y(x) at v (x monotone, increasing or decreasing; clamped ends extend).
double interp(const std::vector<double>& x, const std::vector<double>& y, double v);
// Central-difference slope of y(eps) at e over +-half.
double tangent_at(const std::vector<double>& eps, const std::vector<double>& y, double e, double half);
void add_char_speeds(const reference::Curve& c, double rho, Quantities& q);
void add_point_stresses(const Scene& s, const std::vector<double>& strains, Quantities& q);
void add_waves(const std::vector<Wave>& waves, Quantities& q);
std::string strain_name(double eps);
std::string gauge_name(double x);

}  // namespace smawave::calibrate::detail
