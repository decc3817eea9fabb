#pragma once
// The point driver: a strain- or stress-controlled history at one material point, integrated
// with any PointIntegrator (the `smawave point` subcommand and the reference backbone use it).
//
// Strain control: load at strain_rate (its sign follows strain_max) from zero to strain_max;
// if unload, then reverse at the same rate until the stress returns to zero (the last call is
// shortened by a secant iteration so that the final row has zero stress within 1e-10 of the
// peak). Stress control: drive the stress to stress_max at the stress rate E_A |strain_rate|,
// each call solving for the strain rate that gives the target stress (secant iteration on the
// call's strain rate, tolerance 1e-9 |stress_max|); if unload, back to zero at the same rate.
// The model has no reverse transformation: unloading is elastic (with E(n)) unless the stress
// reverses far enough to transform or yield the other way.
// Rows are written at `samples` equally spaced times over the loading (unloading continues at
// the same interval). Each integrator call advances at most max_strain_increment of strain.
// speed = sqrt(max(d sigma / d eps, 0) / density), by central differences between rows.
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "smawave/core/registry.hpp"
#include "smawave/material/model.hpp"
#include "smawave/point/integrator.hpp"

namespace smawave {

// What a point path prescribes (point.control): the strain, or the stress.
enum class PathControl { strain, stress };
std::span<const NamedChoice<PathControl>> path_controls();  // {strain, "strain"}, {stress, "stress"}
inline std::span<const NamedChoice<PathControl>> registry_of(PathControl) { return path_controls(); }
std::string name_of(PathControl v);

// A path as typed values (the case load checks point.* under their keys; a path built in code
// with a zero rate or peak or fewer than 2 samples is a programming error, InternalError).
struct PointPath {
  PathControl control = PathControl::strain;
  double strain_rate = 1000.0;     // 1/s (magnitude; the sign is taken from the peak)
  double strain_max = 0.12;        // peak strain for strain control (negative: compression)
  double stress_max = 0.0;         // Pa, peak stress for stress control
  bool unload = false;
  int samples = 2000;
  double max_strain_increment = 1e-5;  // per integrator call
};

struct PointRow {
  double t, strain, stress, eps_tr, eps_p, n, R;
  Stage stage;
  double speed;
};

std::vector<PointRow> drive_point(const Model1D& model, PointIntegrator& integrator,
                                  const PointPath& path, double density);

// Monotone sigma(eps) of strain-controlled loading at strain_rate to strain_max (signed), with
// `samples` points from (0, 0): the backbone curve of the reference solver. Where viscous
// overstress would make sigma dip, the running extreme is kept so the curve is monotone.
std::vector<std::pair<double, double>> backbone(const Model1D& model, PointIntegrator& integrator,
                                                double strain_rate, double strain_max,
                                                int samples);

}  // namespace smawave
