// [point], [output], [limits] and [calibration]: the point path, what a run writes, what it may
// cost, and what `smawave calibrate` fits when the command line does not say.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "smawave/core/registry.hpp"
#include "schema.hpp"

namespace smawave::config::detail {

namespace {
using S = Scene;
constexpr double MPa = 1e6;

constexpr NamedChoice<FieldFormat> kFieldFormats[] = {{FieldFormat::none, "none"}, {FieldFormat::hdf5, "hdf5"}};
std::span<const NamedChoice<FieldFormat>> field_formats() { return kFieldFormats; }

void add_point_and_output(std::vector<Key>& k) {
  // [point]
  k.push_back(choice("point", "control", "what the point path prescribes: strain or stress",
                     std::function([](S& s) -> PathControl& { return s.point.control; }), path_controls()));
  k.push_back(number("point", "strain_rate_per_s", "1/s, strain rate of the point path",
                     [](S& s) -> double& { return s.point.strain_rate; }, 1.0, positive));
  k.push_back(number("point", "strain_max", "-, peak strain (negative: compression)",
                     [](S& s) -> double& { return s.point.strain_max; }, 1.0));
  k.push_back(number("point", "stress_max_MPa", "MPa, peak stress for control = stress",
                     [](S& s) -> double& { return s.point.stress_max; }, MPa));
  k.push_back(boolean("point", "unload", "unload to zero stress after the peak",
                      [](S& s) -> bool& { return s.point.unload; }));
  k.push_back(integer("point", "samples", "rows of point.csv",
                      [](S& s) -> int& { return s.point.samples; }, 2));
  // [output]
  k.push_back(number("output", "end_time_ms", "ms, end of the run",
                     [](S& s) -> double& { return s.output.end_time; }, 1e-3, positive));
  k.push_back(number_array("output", "profile_times_ms", "ms, times of the stress profiles",
                           [](S& s) -> std::vector<double>& { return s.output.profile_times; }, 1e-3,
                           nonnegative));
  k.push_back(number_array("output", "gauges_m", "m, gauge positions from the fixed end",
                           [](S& s) -> std::vector<double>& { return s.output.gauges; }, 1.0, nonnegative));
  k.push_back(integer("output", "profile_points", "samples per profile (0: one per cell)",
                      [](S& s) -> int& { return s.output.profile_points; }, 0));
  k.push_back(number("output", "xt_interval_ms", "ms, time between x-t snapshots (0: end time / 300)",
                     [](S& s) -> double& { return s.output.xt_interval; }, 1e-3, nonnegative));
  k.push_back(integer("output", "xt_columns",
                      "columns of the x-t field (xt.csv, front analysis); 0: automatic (MPM, MOL: min(cells, 400); "
                      "reference: 200); N: N columns, at most one per cell (MOL) or particle (MPM), so "
                      "rod.cells x particles_per_cell gives full resolution",
                      [](S& s) -> int& { return s.output.xt_columns; }, 0));
  k.push_back(choice("output", "fields",
                     "full fields (stress, velocity, strain, eps_tr, eps_p, n, R, stage per cell or particle, with "
                     "positions): none, or hdf5 = fields.h5 and fields.xmf (ParaView, VisIt), written as the run goes",
                     std::function([](S& s) -> FieldFormat& { return s.output.fields; }), field_formats()));
  k.push_back(number("output", "field_interval_ms",
                     "ms, time between full-field snapshots (output.fields = hdf5); 0: every step (MPM: every time "
                     "step; MOL: every CFL step rod.cfl dx / c_max)",
                     [](S& s) -> double& { return s.output.field_interval; }, 1e-3, nonnegative));
  k.push_back(boolean("output", "plots", "write PNG figures",
                      [](S& s) -> bool& { return s.output.plots; }));
}

void add_limits_and_calibration(std::vector<Key>& k) {
  // [limits] -- what a run may cost; raise them for a run that means it (docs/reliability.md).
  k.push_back(number("limits", "memory_GiB", "GiB, largest estimated memory of a run (fields and solver state)",
                     [](S& s) -> double& { return s.limits.memory_GiB; }, 1.0, positive));
  k.push_back(number("limits", "steps", "-, largest estimated number of time steps (rod) or integrator calls (point)",
                     [](S& s) -> double& { return s.limits.steps; }, 1.0, positive));
  k.push_back(number("limits", "cell_steps", "-, largest estimated cells (or particles) x time steps of a rod run",
                     [](S& s) -> double& { return s.limits.cell_steps; }, 1.0, positive));
  k.push_back(number("limits", "disk_GiB", "GiB, largest estimated size of the full fields (output.fields = hdf5, before compression)",
                     [](S& s) -> double& { return s.limits.disk_GiB; }, 1.0, positive));
  k.push_back(number("limits", "budget_factor", "-, a stepping loop fails when it needs this many times its estimate",
                     [](S& s) -> double& { return s.limits.budget_factor; }, 1.0,
                     [](double v) { return v >= 1.0 ? std::string{} : std::string{"must be at least 1"}; }));
  // [calibration] -- what `smawave calibrate` fits when the command line does not say.
  {
    Key c = text("calibration", "params", "case keys to fit, KEY or KEY:LO:HI (bounds, in the key's unit), comma separated",
                   [](S& s) -> std::string& { return s.calibration.params; }, {});
    auto set = c.set;
    c.set = [set](Scene& s, const toml::node& n) {
      set(s, n);
      for (const auto& item : split_list(s.calibration.params, ',')) {
        const std::string key = item.substr(0, item.find(':'));
        const Key* found = find_key(key);
        if (!found || found->type != Type::number)
          throw KeyError{"calibration.params", node_text(n), "'" + key + "' is not a number key of the case (smawave keys)"};
        if (item.find(':') != std::string::npos && std::count(item.begin(), item.end(), ':') != 2)
          throw KeyError{"calibration.params", node_text(n), "'" + item + "': expected KEY or KEY:LO:HI"};
      }
    };
    k.push_back(std::move(c));
  }
  {
    Key c = text("calibration", "targets",
                   "targets QUANTITY=VALUE[+-SIGMA] in the quantity's unit (m/s, MPa, ms), separated by ';' "
                   "(quantities: docs/calibration.md)",
                   [](S& s) -> std::string& { return s.calibration.targets; }, {});
    auto set = c.set;
    c.set = [set](Scene& s, const toml::node& n) {
      set(s, n);
      for (const auto& item : split_list(s.calibration.targets, ';')) {
        const auto eq = item.find('=');
        const auto pm = item.find("+-");
        auto number_at = [&](std::size_t b, std::size_t e) {
          const std::string t = item.substr(b, e == std::string::npos ? std::string::npos : e - b);
          char* end = nullptr;
          const double v = std::strtod(t.c_str(), &end);
          return !t.empty() && end && *end == '\0' && std::isfinite(v);
        };
        if (eq == std::string::npos || eq == 0 || !number_at(eq + 1, pm) ||
            (pm != std::string::npos && !number_at(pm + 2, std::string::npos)))
          throw KeyError{"calibration.targets", node_text(n), "'" + item + "': expected QUANTITY=VALUE[+-SIGMA]"};
      }
    };
    k.push_back(std::move(c));
  }
}

}  // namespace

void add_output_keys(std::vector<Key>& k) {
  add_point_and_output(k);
  add_limits_and_calibration(k);
}

}  // namespace smawave::config::detail

namespace smawave::config {
std::string name_of(FieldFormat f) { return smawave::name_of(detail::field_formats(), f); }
}  // namespace smawave::config
