#pragma once
// Exact characteristic/Riemann reference for the rod (issue [reference]); method, validity and
// measured results in docs/reference.md.
//
// The rod under monotone loading is the p-system eps_t = v_x, rho v_t = sigma(eps)_x with the
// backbone sigma(eps) of Scene.solver.backbone ("driven": the point model at the nominal strain
// rate; "rate_independent": closed form), approximated by a polygon of
// Scene.solver.reference_segments segments and solved exactly on it by front tracking
// (reference/front_tracking.hpp), entropy (Liu) Riemann solutions at every event
// (reference/riemann.hpp).
#include <span>

#include "smawave/core/registry.hpp"
#include "smawave/core/result.hpp"
#include "smawave/reference/backbone.hpp"
#include "smawave/scene/scene.hpp"

namespace smawave {

// The registry of backbones (solver.backbone): driven, rate_independent, each with what builds
// its curve (reference::scene_backbone calls it; src/reference/backbone.cpp).
struct BackboneEntry {
  Backbone id;
  std::string_view name;
  reference::Curve (*make)(const Scene& scene, double sigma_cap, double eps_cap, double sigma_need);
};
std::span<const BackboneEntry> backbones();
std::string name_of(Backbone b);
inline std::span<const BackboneEntry> registry_of(Backbone) { return backbones(); }

// Solve the scene exactly (front tracking on a piecewise-linear backbone) and sample it at the
// scene's output times and gauges. Fills, with solver = "reference":
//  - profiles at output.profile_times on max(rod.cells, 200) points (output.profile_points if
//    set), gauges at output.gauges every end_time / 1000, xt on 200 x 201 points (or
//    output.xt_columns, output.xt_interval);
//  - waves: one entry per wave (a fan of polygon fronts is one entry; speed is its
//    stress-weighted mean, speed_leading / speed_trailing its edges), kind from the stages it
//    spans (composite when it bridges stages, reflected_* when it moves towards x = L);
//  - reflection: the first arrival at the fixed end, with eqs. (72b) and (74);
//  - notes and stats: where the solution unloads outside an elastic stage (validity), counts.
// Throws InputError for a load the backbone cannot carry, a history that changes sign, an
// unknown backbone; SolverError when the backbone's point integration fails.
// Whether the reference is the exact solution of the scene, or only the solution on a backbone
// that the scene's viscous law departs from. Exact: an elastic scene, or a traction load whose
// double (after reflection) stays below the first threshold; or the rate_independent
// backbone with overstress scales Z1 (and Z2 with plasticity) at most kExactOverstress of the
// transformation start stress (the viscous rod is then within that fraction of the backbone).
inline constexpr double kExactOverstress = 1e-3;
struct ReferenceValidity {
  bool exact = false;
  std::string why;  // one sentence for summary.json and the report
};
ReferenceValidity reference_validity(const Scene& s);

RodResult run_reference(const Scene& scene);
// The dense backbone run_reference(scene) solves on (in the loading direction, up to 2.5 times
// the largest traction), and the reference on a given dense backbone instead: the calibrate
// layer carries a backbone's sensitivity through the reference by perturbing the curve.
reference::Curve reference_backbone(const Scene& scene);
RodResult run_reference(const Scene& scene, const reference::Curve& dense);

}  // namespace smawave
