// [physics], [rod] and [loading]: what flows, the rod's geometry and the load at x = L.
#include "smawave/core/units.hpp"
#include "schema.hpp"

namespace smawave::config::detail {

thread_local LoadingScratch* g_loading = nullptr;

namespace {
using S = Scene;

void add_physics_and_rod(std::vector<Key>& k) {
  // [physics]
  k.push_back(boolean("physics", "transformation", "phase transformation flow on/off",
                      [](S& s) -> bool& { return s.physics.transformation; }));
  k.push_back(boolean("physics", "plasticity", "plastic flow on/off",
                      [](S& s) -> bool& { return s.physics.plasticity; }));
  k.push_back(boolean("physics", "rate_dependence", "strain-rate dependent thresholds on/off",
                      [](S& s) -> bool& { return s.physics.rate_dependence; }));
  // [rod]
  k.push_back(number("rod", "length_m", "m, rod length, from the fixed end x = 0 to the loaded end",
                     [](S& s) -> double& { return s.rod.length; }, 1.0, positive));
  k.push_back(number("rod", "density_kg_m3", "kg/m^3, density (not given by the paper)",
                     [](S& s) -> double& { return s.rod.density; }, 1.0, positive));
  k.push_back(integer("rod", "cells", "MOL cells and MPM background cells",
                      [](S& s) -> int& { return s.rod.cells; }, 1));
  k.push_back(integer("rod", "particles_per_cell", "MPM particles per cell",
                      [](S& s) -> int& { return s.rod.particles_per_cell; }, 1));
  k.push_back(number("rod", "cfl", "-, safety factor on the stable time step",
                     [](S& s) -> double& { return s.rod.cfl; }, 1.0, positive));
}

// The loading history: kind, times, values (one key per kind, each in its unit) and ramp;
// collected in g_loading and assembled by the loader once the whole file is read.
void add_loading(std::vector<Key>& k) {
  // [loading]
  k.push_back(choice("loading", "kind", "what the loaded end x = L is given: a traction (stress) or a velocity",
                     std::function([](S& s) -> LoadKind& { return s.loading.kind; }), load_kinds()));
  {
    Key times{"loading", "times_ms", Type::number_array, "ms, start time of each load value", {}, {}};
    times.set = [](Scene&, const toml::node& n) {
      g_loading->times = read_numbers(n, "loading.times_ms", 1e-3, nonnegative, false);
      for (std::size_t i = 1; i < g_loading->times.size(); ++i)
        if (!(g_loading->times[i] > g_loading->times[i - 1]))
          throw KeyError{"loading.times_ms", node_text(n), "times must increase strictly"};
      g_loading->have_times = true;
    };
    times.get = [](const Scene& s, toml::table& t) {
      toml::array a;
      for (double v : s.loading.history.breakpoints()) a.push_back(units::s_to_ms(v));
      t.insert_or_assign("times_ms", std::move(a));
    };
    k.push_back(std::move(times));
  }
  for (const char* vname : {"values_MPa", "values_m_per_s"}) {
    const std::string name = vname;
    const bool is_stress = name == "values_MPa";
    Key vals{"loading", name, Type::number_array,
             is_stress ? "MPa, traction values (kind = traction)"
                       : "m/s, velocity values (kind = velocity)", {}, {}};
    vals.set = [name, is_stress](Scene& s, const toml::node& n) {
      const std::string path = "loading." + name;
      const bool traction = s.loading.kind == LoadKind::traction;
      if (traction != is_stress)
        throw KeyError{path, node_text(n),
                       traction ? "not for kind = \"traction\" (use values_MPa)"
                                : "not for kind = \"velocity\" (use values_m_per_s)"};
      g_loading->values = read_numbers(n, path, is_stress ? 1e6 : 1.0, any_value, false);
      g_loading->have_values = true;
      g_loading->values_key = path;
    };
    vals.get = [name, is_stress](const Scene& s, toml::table& t) {
      if ((s.loading.kind == LoadKind::traction) != is_stress) return;
      toml::array a;
      for (double v : s.loading.history.values()) a.push_back(is_stress ? units::Pa_to_MPa(v) : v);
      t.insert_or_assign(name, std::move(a));
    };
    k.push_back(std::move(vals));
  }
  {
    Key ramp{"loading", "ramp", Type::boolean, "piecewise-linear history (default: piecewise constant)", {}, {}};
    ramp.set = [](Scene&, const toml::node& n) {
      auto b = n.as_boolean();
      if (!b) throw KeyError{"loading.ramp", node_text(n), "expected a boolean (true or false)"};
      g_loading->ramp = b->get();
    };
    ramp.get = [](const Scene& s, toml::table& t) { t.insert_or_assign("ramp", s.loading.history.ramp()); };
    k.push_back(std::move(ramp));
  }
}

}  // namespace

void add_rod_keys(std::vector<Key>& k) {
  add_physics_and_rod(k);
  add_loading(k);
}

}  // namespace smawave::config::detail
