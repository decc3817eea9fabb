// Case files: the schema of every key, its type, unit, default and check, in one table.
// Reading walks the schema (so that material.preset is applied before the material overrides);
// unknown keys are found by walking the file. Writing the resolved scene walks the schema again.
#include "smawave/io/case.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <filesystem>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "smawave/core/error.hpp"
#include "smawave/core/text.hpp"
#include "smawave/io/toml_read.hpp"
#include "smawave/core/units.hpp"
#include "smawave/point/integrator.hpp"
#include "smawave/rod/mol.hpp"

namespace smawave::io {
namespace {

enum class Type { number, integer, boolean, string, number_array };

// A check returns an empty string when the value is acceptable, else the reason.
using NumCheck = std::function<std::string(double)>;

struct Key {
  std::string table, name;
  Type type;
  std::string doc;  // unit and meaning, for `smawave --help-keys` and docs
  std::function<void(Scene&, const toml::node&)> set;
  std::function<void(const Scene&, toml::table&)> get;  // writes the resolved value
  std::vector<std::string> choices = {};  // the registry's names for a choice key
  std::string path() const { return table + "." + name; }
};

std::string positive(double v) { return v > 0.0 ? "" : "must be positive"; }
std::string nonnegative(double v) { return v >= 0.0 ? "" : "must not be negative"; }
std::string any_value(double) { return ""; }
std::string poisson(double v) { return (v > -1.0 && v < 0.5) ? "" : "must be in (-1, 0.5)"; }

std::string node_text(const toml::node& n) {
  std::ostringstream os;
  if (auto s = n.as_string()) os << '"' << s->get() << '"';
  else if (n.is_array()) os << toml::toml_formatter{*n.as_array()};
  else if (n.is_table()) os << "{table}";
  else n.visit([&](auto&& v) { os << v; });
  std::string out = os.str();
  std::replace(out.begin(), out.end(), '\n', ' ');
  return out;
}

struct Ctx {
  std::string file;
};

// Builders ---------------------------------------------------------------------------------
using RefD = std::function<double&(Scene&)>;

double as_number(const toml::node& n, bool& ok) {
  const auto v = toml_number(n);
  ok = v.has_value();
  return v.value_or(0.0);
}

}  // namespace

// Thrown inside setters without the file name; load_case adds it.
struct KeyError {
  std::string key, value, reason;
};

namespace {

// Where each key's value came from, so that a message names the file and line, or --set, and
// shows the value as the user wrote it.
struct Origins {
  std::string file;
  std::vector<std::string> lines;           // the case file's text, by line
  std::map<std::string, std::string> sets;  // dotted key -> value text of --set
  const toml::table* root = nullptr;

  const toml::node* node(const std::string& key) const {
    return root ? root->at_path(key).node() : nullptr;
  }
  std::string where(const std::string& key) const {
    if (sets.count(key)) return "--set";
    if (const auto* n = node(key); n && n->source().begin.line > 0)
      return fmt::format("{}:{}", file, n->source().begin.line);
    return file;
  }
  // The value as written: the --set text, or the characters of the value in the file.
  std::string written(const std::string& key, const std::string& fallback) const {
    if (auto it = sets.find(key); it != sets.end()) return it->second;
    const auto* n = node(key);
    if (!n) return fallback;
    const auto& src = n->source();
    const auto line = static_cast<std::size_t>(src.begin.line);
    if (line == 0 || line > lines.size() || src.end.line != src.begin.line || src.end.column <= src.begin.column)
      return fallback;
    const std::string& text = lines[line - 1];
    const auto b = static_cast<std::size_t>(src.begin.column - 1), e = static_cast<std::size_t>(src.end.column - 1);
    return b < text.size() ? text.substr(b, std::min(e, text.size()) - b) : fallback;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& fallback, const std::string& why) const {
    throw InputError(where(key), key, written(key, fallback), why);
  }
};

}  // namespace

namespace {

Key number(std::string tab, std::string name, std::string doc, RefD ref, double scale,
           NumCheck check = any_value) {
  Key k{tab, name, Type::number, std::move(doc), {}, {}};
  const std::string path = tab + "." + name;
  k.set = [ref, scale, check, path](Scene& s, const toml::node& n) {
    bool ok = false;
    const double v = as_number(n, ok);
    if (!ok) throw KeyError{path, node_text(n), "expected a number"};
    if (!std::isfinite(v)) throw KeyError{path, node_text(n), "must be finite"};
    if (auto why = check(v); !why.empty()) throw KeyError{path, node_text(n), why};
    ref(s) = v * scale;
  };
  k.get = [ref, scale, name](const Scene& s, toml::table& t) {
    t.insert_or_assign(name, ref(const_cast<Scene&>(s)) / scale);
  };
  return k;
}

Key integer(std::string tab, std::string name, std::string doc, std::function<int&(Scene&)> ref,
            int min_value) {
  Key k{tab, name, Type::integer, std::move(doc), {}, {}};
  const std::string path = tab + "." + name;
  k.set = [ref, min_value, path](Scene& s, const toml::node& n) {
    auto i = n.as_integer();
    if (!i) throw KeyError{path, node_text(n), "expected an integer"};
    if (i->get() < min_value || i->get() > 100000000)
      throw KeyError{path, node_text(n), fmt::format("must be an integer in {}..100000000", min_value)};
    ref(s) = static_cast<int>(i->get());
  };
  k.get = [ref, name](const Scene& s, toml::table& t) {
    t.insert_or_assign(name, static_cast<int64_t>(ref(const_cast<Scene&>(s))));
  };
  return k;
}

Key boolean(std::string tab, std::string name, std::string doc, std::function<bool&(Scene&)> ref) {
  Key k{tab, name, Type::boolean, std::move(doc), {}, {}};
  const std::string path = tab + "." + name;
  k.set = [ref, path](Scene& s, const toml::node& n) {
    auto b = n.as_boolean();
    if (!b) throw KeyError{path, node_text(n), "expected a boolean (true or false)"};
    ref(s) = b->get();
  };
  k.get = [ref, name](const Scene& s, toml::table& t) {
    t.insert_or_assign(name, ref(const_cast<Scene&>(s)));
  };
  return k;
}

Key choice(std::string tab, std::string name, std::string doc,
           std::function<std::string&(Scene&)> ref, std::vector<std::string> allowed) {
  Key k{tab, name, Type::string, std::move(doc), {}, {}};
  const std::string path = tab + "." + name;
  k.set = [ref, allowed, path](Scene& s, const toml::node& n) {
    auto str = n.as_string();
    if (!str) throw KeyError{path, node_text(n), "expected a string"};
    const std::string v = str->get();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      const std::string near = nearest(v, allowed);
      throw KeyError{path, node_text(n),
                     fmt::format("unknown value (known: {}){}", list,
                                 near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near))};
    }
    ref(s) = v;
  };
  k.get = [ref, name](const Scene& s, toml::table& t) {
    t.insert_or_assign(name, ref(const_cast<Scene&>(s)));
  };
  k.choices = allowed;
  return k;
}

// An array of finite numbers (a single number counts as a one-element array), each checked and scaled.
std::vector<double> read_numbers(const toml::node& n, const std::string& path, double scale, const NumCheck& check,
                                 bool allow_scalar = true) {
  std::vector<double> out;
  auto take = [&](const toml::node& el) {
    bool ok = false;
    const double v = as_number(el, ok);
    if (!ok) throw KeyError{path, node_text(n), "expected an array of numbers"};
    if (!std::isfinite(v)) throw KeyError{path, node_text(n), "values must be finite"};
    if (auto why = check(v); !why.empty()) throw KeyError{path, node_text(n), "values " + why};
    out.push_back(v * scale);
  };
  if (auto arr = n.as_array()) {
    for (const auto& el : *arr) take(el);
    if (!allow_scalar && out.empty()) throw KeyError{path, node_text(n), "expected a non-empty array of numbers"};
  } else if (allow_scalar) {
    take(n);
  } else {
    throw KeyError{path, node_text(n), "expected a non-empty array of numbers"};
  }
  return out;
}

Key number_array(std::string tab, std::string name, std::string doc,
                 std::function<std::vector<double>&(Scene&)> ref, double scale,
                 NumCheck check = any_value) {
  Key k{tab, name, Type::number_array, std::move(doc), {}, {}};
  const std::string path = tab + "." + name;
  k.set = [ref, scale, check, path](Scene& s, const toml::node& n) {
    ref(s) = read_numbers(n, path, scale, check);
  };
  k.get = [ref, scale, name](const Scene& s, toml::table& t) {
    toml::array a;
    for (double v : ref(const_cast<Scene&>(s))) a.push_back(v / scale);
    t.insert_or_assign(name, std::move(a));
  };
  return k;
}

// Loading values live in Scene.loading.history; they are collected here and assembled after
// the whole file is read (times, values and ramp come from three keys).
struct LoadingScratch {
  std::vector<double> times, values;
  bool ramp = false;
  bool have_times = false, have_values = false;
  std::string values_key;
};
thread_local LoadingScratch* g_loading = nullptr;

const Key* find_key(const std::string& path);
// Items of a separated list, blanks trimmed, empty items dropped.
std::vector<std::string> split_list(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    while (!cur.empty() && cur.front() == ' ') cur.erase(cur.begin());
    while (!cur.empty() && cur.back() == ' ') cur.pop_back();
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (char c : s) {
    if (c == sep) flush();
    else cur += c;
  }
  flush();
  return out;
}

const std::vector<Key>& schema() {
  using S = Scene;
  static const std::vector<Key> keys = [] {
    const double MPa = 1e6;
    std::vector<Key> k;
    // [material] -- the preset first, so that the keys after it override it.
    {
      Key p{"material", "preset", Type::string,
            "parameter set: niti-tension (Table 2) or niti-compression (Table 3); keys after it override it", {}, {}};
      p.set = [](Scene& s, const toml::node& n) {
        auto str = n.as_string();
        if (!str) throw KeyError{"material.preset", node_text(n), "expected a string"};
        try {
          s.material = preset(str->get());
        } catch (const InputError& e) {
          throw KeyError{"material.preset", node_text(n), e.reason()};
        }
      };
      p.get = [](const Scene& s, toml::table& t) { t.insert_or_assign("preset", s.material.preset); };
      p.choices = preset_names();
      k.push_back(std::move(p));
    }
    k.push_back(number("material", "E_A_MPa", "MPa, austenite Young's modulus",
                       [](S& s) -> double& { return s.material.E_A; }, MPa, positive));
    k.push_back(number("material", "E_M_MPa", "MPa, martensite Young's modulus",
                       [](S& s) -> double& { return s.material.E_M; }, MPa, positive));
    k.push_back(number("material", "nu_A", "-, austenite Poisson ratio",
                       [](S& s) -> double& { return s.material.nu_A; }, 1.0, poisson));
    k.push_back(number("material", "nu_M", "-, martensite Poisson ratio",
                       [](S& s) -> double& { return s.material.nu_M; }, 1.0, poisson));
    k.push_back(number("material", "sigma_s0_tr_MPa", "MPa, transformation start stress",
                       [](S& s) -> double& { return s.material.sigma_s0_tr; }, MPa, positive));
    k.push_back(number("material", "sigma_f0_tr_MPa", "MPa, transformation finish stress",
                       [](S& s) -> double& { return s.material.sigma_f0_tr; }, MPa, positive));
    k.push_back(number("material", "sigma_y0_p_MPa", "MPa, initial plastic yield stress",
                       [](S& s) -> double& { return s.material.sigma_y0_p; }, MPa, positive));
    k.push_back(number("material", "eps_m", "-, maximum transformation strain",
                       [](S& s) -> double& { return s.material.eps_m; }, 1.0, positive));
    k.push_back(number("material", "C_A_MPa_per_K", "MPa/K, temperature slope of sigma_s",
                       [](S& s) -> double& { return s.material.C_A; }, MPa));
    k.push_back(number("material", "C_M_MPa_per_K", "MPa/K, temperature slope of sigma_f",
                       [](S& s) -> double& { return s.material.C_M; }, MPa));
    k.push_back(number("material", "C1", "-, rate sensitivity of sigma_s (eq. 22a)",
                       [](S& s) -> double& { return s.material.C1; }, 1.0));
    k.push_back(number("material", "C2", "-, rate sensitivity of sigma_f (eq. 22b)",
                       [](S& s) -> double& { return s.material.C2; }, 1.0));
    k.push_back(number("material", "C3", "-, rate sensitivity of sigma_y",
                       [](S& s) -> double& { return s.material.C3; }, 1.0));
    k.push_back(number("material", "k1_MPa", "MPa, transformation back-stress modulus",
                       [](S& s) -> double& { return s.material.k1; }, MPa, nonnegative));
    k.push_back(number("material", "k2", "-, transformation back-stress recall",
                       [](S& s) -> double& { return s.material.k2; }, 1.0, nonnegative));
    k.push_back(number("material", "k3_MPa", "MPa, plastic back-stress modulus",
                       [](S& s) -> double& { return s.material.k3; }, MPa, nonnegative));
    k.push_back(number("material", "k4", "-, plastic back-stress recall",
                       [](S& s) -> double& { return s.material.k4; }, 1.0, nonnegative));
    k.push_back(number("material", "Z1_MPa", "MPa, transformation overstress scale (eq. 18)",
                       [](S& s) -> double& { return s.material.Z1; }, MPa, positive));
    k.push_back(number("material", "Z2_MPa", "MPa, plastic overstress scale (eq. 31)",
                       [](S& s) -> double& { return s.material.Z2; }, MPa, positive));
    k.push_back(number("material", "n1", "-, transformation overstress exponent",
                       [](S& s) -> double& { return s.material.n1; }, 1.0, positive));
    k.push_back(number("material", "n2", "-, plastic overstress exponent",
                       [](S& s) -> double& { return s.material.n2; }, 1.0, positive));
    k.push_back(number("material", "m", "-, isotropic hardening rate (eq. 33)",
                       [](S& s) -> double& { return s.material.m; }, 1.0, nonnegative));
    k.push_back(number("material", "R1_MPa", "MPa, isotropic hardening saturation (eq. 33)",
                       [](S& s) -> double& { return s.material.R1; }, MPa, nonnegative));
    k.push_back(number("material", "rate_ref_per_s", "1/s, lambda_dot = rate_ref <F/Z>^n",
                       [](S& s) -> double& { return s.material.rate_ref; }, 1.0, positive));
    k.push_back(number("material", "nominal_strain_rate_per_s",
                       "1/s, strain rate of eqs. (22a,b) (rate_source = nominal)",
                       [](S& s) -> double& { return s.material.nominal_strain_rate; }, 1.0, positive));
    k.push_back(number("material", "ref_strain_rate_per_s", "1/s, eps_dot_0 of eqs. (22a,b)",
                       [](S& s) -> double& { return s.material.ref_strain_rate; }, 1.0, positive));
    {
      Key r{"material", "rate_source", Type::string,
            "strain rate in the rate-dependent thresholds (eqs. 22a,b): the scene's nominal rate or the point's local rate", {}, {}};
      r.set = [](Scene& s, const toml::node& n) {
        auto str = n.as_string();
        const std::string v = str ? str->get() : "";
        if (v == "nominal") s.material.rate_source = RateSource::nominal;
        else if (v == "local") s.material.rate_source = RateSource::local;
        else throw KeyError{"material.rate_source", node_text(n), "expected \"nominal\" or \"local\""};
      };
      r.get = [](const Scene& s, toml::table& t) {
        t.insert_or_assign("rate_source", s.material.rate_source == RateSource::local ? "local" : "nominal");
      };
      r.choices = {"nominal", "local"};
      k.push_back(std::move(r));
    }
    k.push_back(number("material", "temperature_K", "K, temperature of the scene",
                       [](S& s) -> double& { return s.material.temperature; }, 1.0, positive));
    k.push_back(number("material", "T0_K", "K, reference temperature of the tables",
                       [](S& s) -> double& { return s.material.T0; }, 1.0, positive));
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
    // [loading]
    {
      Key kind{"loading", "kind", Type::string, "what the loaded end x = L is given: a traction (stress) or a velocity", {}, {}};
      kind.set = [](Scene& s, const toml::node& n) {
        auto str = n.as_string();
        const std::string v = str ? str->get() : "";
        if (v == "traction") s.loading.kind = LoadKind::traction;
        else if (v == "velocity") s.loading.kind = LoadKind::velocity;
        else throw KeyError{"loading.kind", node_text(n), "expected \"traction\" or \"velocity\""};
      };
      kind.get = [](const Scene& s, toml::table& t) {
        t.insert_or_assign("kind", s.loading.kind == LoadKind::velocity ? "velocity" : "traction");
      };
      kind.choices = {"traction", "velocity"};
      k.push_back(std::move(kind));
    }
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
    // [solver]
    k.push_back(choice("solver", "rod", "rod solver: material point method, method of lines, or the exact reference",
                       [](S& s) -> std::string& { return s.solver.rod; }, {"mpm", "mol", "reference"}));
    k.push_back(choice("solver", "point_integrator",
                       "integrator of the constitutive ODE at each material point (MPM rod, point paths)",
                       [](S& s) -> std::string& { return s.solver.point_integrator; },
                       point_integrator_names()));
    k.push_back(choice("solver", "mol_integrator",
                       "time integrator of the method-of-lines rod (local: SSP at the CFL step, flowing cells relaxed per cell)",
                       [](S& s) -> std::string& { return s.solver.mol_integrator; },
                       mol_integrator_names()));
    k.push_back(choice("solver", "mol_ssp",
                       "SSP Runge-Kutta table of mol_integrator = ssp, split or local (auto: ssprk33 for split, ssprk104 otherwise)",
                       [](S& s) -> std::string& { return s.solver.mol_ssp; }, {"auto", "ssprk104", "ssprk33"}));
    k.push_back(number("solver", "mol_split_cfl",
                       "-, largest c_max h / dx of mol_integrator = split's step while cells flow (0: the SSP step; docs/mol.md)",
                       [](S& s) -> double& { return s.solver.mol_split_cfl; }, 1.0, nonnegative));
    k.push_back(number("solver", "rtol", "-, relative tolerance (rod integrator and point integrator)",
                       [](S& s) -> double& { return s.solver.rtol; }, 1.0, positive));
    k.push_back(number("solver", "atol", "-, absolute tolerance of the rod integrator (scaled unknowns)",
                       [](S& s) -> double& { return s.solver.atol; }, 1.0, positive));
    k.push_back(number("solver", "point_rtol", "-, relative tolerance of the point integrator",
                       [](S& s) -> double& { return s.solver.point.rtol; }, 1.0, positive));
    k.push_back(number("solver", "point_atol_stress_MPa", "MPa, point integrator absolute tolerance on stresses",
                       [](S& s) -> double& { return s.solver.point.atol[0]; }, MPa, positive));
    k.push_back(number("solver", "point_atol_strain", "-, point integrator absolute tolerance on strains",
                       [](S& s) -> double& { return s.solver.point.atol[1]; }, 1.0, positive));
    k.push_back(choice("solver", "butcher_table",
                       "ARKODE table name for arkode-dirk (a DIRK table) or arkode-erk (an ERK table); empty: default",
                       [](S& s) -> std::string& { return s.solver.point.butcher_table; }, {}));
    {
      auto tables = arkode_table_names(true);
      const auto& erk = arkode_table_names(false);
      tables.insert(tables.end(), erk.begin(), erk.end());
      k.back().choices = tables;  // checked against the integrator's family in validate()
    }
    k.push_back(integer("solver", "order", "ARKODE method order 2..5 (0: default)",
                        [](S& s) -> int& { return s.solver.point.order; }, 0));
    k.push_back(number("solver", "fixed_step_us", "us, fixed internal step of the point integrator (0: adaptive)",
                       [](S& s) -> double& { return s.solver.point.fixed_step; }, 1e-6, nonnegative));
    k.push_back(integer("solver", "max_iters", "iteration limit of semi-implicit and return-map",
                        [](S& s) -> int& { return s.solver.point.max_iters; }, 1));
    k.push_back(integer("solver", "max_substeps", "sub-step budget per call of semi-implicit and return-map (step halvings)",
                        [](S& s) -> int& { return s.solver.point.max_substeps; }, 1));
    k.push_back(number("solver", "iter_tol", "-, convergence tolerance (eq. 46 err; Newton)",
                       [](S& s) -> double& { return s.solver.point.iter_tol; }, 1.0, positive));
    k.push_back(boolean("solver", "rootfinding", "locate flow switching and n = 1 by rootfinding",
                        [](S& s) -> bool& { return s.solver.point.rootfinding; }));
    k.push_back(boolean("solver", "point_batch",
                        "MPM with arkode-dirk, arkode-erk or cvode-bdf: the inelastic points of a step in one SUNDIALS solve "
                        "(task-local Newton, worst-point error control, no rootfinding; default false: one solve per point)",
                        [](S& s) -> bool& { return s.solver.point.batch; }));
    k.push_back(choice("solver", "mpm_update", "MPM update order: update stress last, first, or modified USL",
                       [](S& s) -> std::string& { return s.solver.mpm_update; }, {"usl", "usf", "musl"}));
    k.push_back(choice("solver", "mpm_shape", "MPM shape functions: linear hats, GIMP, quadratic B-splines",
                       [](S& s) -> std::string& { return s.solver.mpm_shape; }, {"linear", "gimp", "bspline2"}));
    k.push_back(choice("solver", "mpm_traction",
                       "how the MPM rod applies the end traction: surface (at the rod's current end), layers (eq. 48) "
                       "or the boundary node",
                       [](S& s) -> std::string& { return s.solver.mpm_traction; }, {"surface", "layers", "boundary_node"}));
    k.push_back(integer("solver", "mpm_traction_layers", "h of eq. (48)",
                        [](S& s) -> int& { return s.solver.mpm_traction_layers; }, 1));
    k.push_back(choice("solver", "mpm_strain", "reference (dv/dX, small strain) | current (dv/dx, eq. 61)",
                       [](S& s) -> std::string& { return s.solver.mpm_strain; }, {"reference", "current"}));
    k.push_back(number("solver", "mpm_pic", "-, PIC fraction of the MPM particle velocity update (0: FLIP)",
                       [](S& s) -> double& { return s.solver.mpm_pic; }, 1.0,
                       [](double v) { return v >= 0.0 && v <= 1.0 ? std::string{} : std::string{"must be in [0, 1]"}; }));
    k.push_back(number("solver", "mpm_viscosity_linear", "-, linear artificial viscosity c_L of the MPM rod",
                       [](S& s) -> double& { return s.solver.mpm_viscosity_linear; }, 1.0, nonnegative));
    k.push_back(number("solver", "mpm_viscosity_quadratic", "-, quadratic artificial viscosity c_Q of the MPM rod",
                       [](S& s) -> double& { return s.solver.mpm_viscosity_quadratic; }, 1.0, nonnegative));
    k.push_back(number("solver", "mpm_viscosity_extrema", "-, extra linear viscosity c_E of the MPM rod, only next to a local extremum of the grid velocity (ringing)",
                       [](S& s) -> double& { return s.solver.mpm_viscosity_extrema; }, 1.0, nonnegative));
    k.push_back(boolean("solver", "force_dt", "allow a time step above the stable limit (studies)",
                        [](S& s) -> bool& { return s.solver.force_dt; }));
    k.push_back(number("solver", "dt_us", "us, MPM time step (0: from the CFL condition)",
                       [](S& s) -> double& { return s.solver.dt; }, 1e-6, nonnegative));
    k.push_back(choice("solver", "mol_scheme", "MOL reconstruction: godunov (1st order) or muscl (2nd order)",
                       [](S& s) -> std::string& { return s.solver.mol_scheme; }, {"godunov", "muscl"}));
    k.push_back(choice("solver", "mol_limiter",
                       "MOL slope limiter of the muscl reconstruction: hybrid = superbee where no cell of the stencil "
                       "has flowed, else vanleer; auto = superbee on an elastic scene, else vanleer",
                       [](S& s) -> std::string& { return s.solver.mol_limiter; },
                       {"minmod", "mc", "vanleer", "superbee", "hybrid", "auto"}));
    k.push_back(number("solver", "mol_atol_stress_MPa", "MPa, MOL absolute tolerance on stresses (0: atol times the load)",
                       [](S& s) -> double& { return s.solver.mol_atol_stress; }, MPa, nonnegative));
    k.push_back(number("solver", "mol_atol_velocity_m_per_s", "m/s, MOL absolute tolerance on velocities (0: scaled atol)",
                       [](S& s) -> double& { return s.solver.mol_atol_velocity; }, 1.0, nonnegative));
    k.push_back(number("solver", "mol_atol_strain", "-, MOL absolute tolerance on strains (0: scaled atol)",
                       [](S& s) -> double& { return s.solver.mol_atol_strain; }, 1.0, nonnegative));
    k.push_back(integer("solver", "mol_order", "ARKODE method order of the MOL integrator (0: default)",
                        [](S& s) -> int& { return s.solver.mol_order; }, 0));
    {
      Key ms{"solver", "mol_max_steps", Type::integer,
             "step budget of one MOL run (0: 20 x (ssp, split, local) or 100 x (erk, imex, mri, bdf) the CFL step count, at least 5000)", {}, {}};
      ms.set = [](Scene& s, const toml::node& n) {
        auto i = n.as_integer();
        if (!i || i->get() < 0) throw KeyError{"solver.mol_max_steps", node_text(n), "must be an integer >= 0"};
        s.solver.mol_max_steps = static_cast<long>(i->get());
      };
      ms.get = [](const Scene& s, toml::table& t) {
        t.insert_or_assign("mol_max_steps", static_cast<int64_t>(s.solver.mol_max_steps));
      };
      k.push_back(std::move(ms));
    }
    k.push_back(choice("solver", "backbone", "stress-strain backbone of the exact reference: driven at the nominal rate, or rate independent",
                       [](S& s) -> std::string& { return s.solver.backbone; }, {"driven", "rate_independent"}));
    k.push_back(integer("solver", "reference_segments", "polygon segments of the reference backbone",
                        [](S& s) -> int& { return s.solver.reference_segments; }, 1));
    // [point]
    k.push_back(choice("point", "control", "what the point path prescribes: strain or stress",
                       [](S& s) -> std::string& { return s.point.control; }, {"strain", "stress"}));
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
                       [](S& s) -> std::string& { return s.output.fields; }, {"none", "hdf5"}));
    k.push_back(number("output", "field_interval_ms",
                       "ms, time between full-field snapshots (output.fields = hdf5); 0: every step (MPM: every time "
                       "step; MOL: every CFL step rod.cfl dx / c_max)",
                       [](S& s) -> double& { return s.output.field_interval; }, 1e-3, nonnegative));
    k.push_back(boolean("output", "plots", "write PNG figures",
                        [](S& s) -> bool& { return s.output.plots; }));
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
      Key c = choice("calibration", "params", "case keys to fit, KEY or KEY:LO:HI (bounds, in the key's unit), comma separated",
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
      Key c = choice("calibration", "targets",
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
    return k;
  }();
  return keys;
}

// Top-level keys that describe a scene without changing it.
const std::vector<std::string>& meta_keys() {
  static const std::vector<std::string> k{"title", "description", "figure"};
  return k;
}

const Key* find_key(const std::string& path) {
  for (const auto& k : schema())
    if (k.path() == path) return &k;
  return nullptr;
}

// Apply one --set override to the parsed table.
void apply_override(toml::table& root, const std::string& spec, Origins& origins) {
  const auto eq = spec.find('=');
  const std::string where = "--set";
  if (eq == std::string::npos || eq == 0)
    throw InputError(where, spec, "", "expected --set KEY=VALUE with a dotted key, e.g. material.E_A_MPa=60000");
  const std::string key = spec.substr(0, eq);
  const std::string text = spec.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // The value is read as a TOML value; a bare word that is not TOML is read as a string.
  toml::table holder;
  try {
    holder = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    holder.insert_or_assign("v", text);
  }
  if (holder.get("v")->is_table()) throw InputError(where, key, text, "a table cannot be set with --set");
  toml::table* tab = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (parts[i].empty()) throw InputError(where, key, text, "empty component in dotted key");
    toml::node* n = tab->get(parts[i]);
    if (!n) {
      tab->insert(parts[i], toml::table{});
      n = tab->get(parts[i]);
    }
    if (!n->is_table()) throw InputError(where, key, text, fmt::format("{} is not a table", parts[i]));
    tab = n->as_table();
  }
  if (parts.back().empty()) throw InputError(where, key, text, "empty component in dotted key");
  tab->insert_or_assign(parts.back(), *holder.get("v"));
  origins.sets[key] = text;
}

}  // namespace

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  return nearest_name(word, candidates);
}

namespace {

// A TOML value in its shortest form (0.3, not 0.29999999999999999; 53453.0 stays a float).
std::string short_toml(const toml::node& n) {
  if (auto f = n.as_floating_point()) {
    std::string v = fmt::format("{}", f->get());
    if (v.find_first_of(".eE") == std::string::npos && v.find("inf") == std::string::npos &&
        v.find("nan") == std::string::npos)
      v += ".0";
    return v;
  }
  if (auto str = n.as_string()) return '"' + str->get() + '"';
  if (auto arr = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < arr->size(); ++i) out += (i ? ", " : "") + short_toml(*arr->get(i));
    return out + "]";
  }
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

}  // namespace

std::vector<KeyInfo> key_infos() {
  static const char* type_names[] = {"number", "integer", "boolean", "string", "array of numbers"};
  const Scene defaults;
  std::vector<KeyInfo> out;
  for (const auto& k : schema()) {
    KeyInfo info;
    info.path = k.path();
    info.type = type_names[static_cast<int>(k.type)];
    // "MPa, austenite Young's modulus" -> unit MPa and the description.
    const auto comma = k.doc.find(", ");
    const std::string head = comma == std::string::npos ? "" : k.doc.substr(0, comma);
    if (!head.empty() && head.size() <= 8 && head.find(' ') == std::string::npos) {
      info.unit = head;
      info.description = k.doc.substr(comma + 2);
    } else {
      info.description = k.doc;
    }
    if (info.unit == "-") info.unit = "1";
    toml::table t;
    k.get(defaults, t);
    if (const toml::node* n = t.get(k.name)) info.default_text = short_toml(*n);
    if (k.path() == "material.preset" && info.default_text == "\"\"") info.default_text = "\"niti-tension\"";
    info.choices = k.choices;
    out.push_back(std::move(info));
  }
  return out;
}

std::string key_value_text(const Scene& s, const std::string& path) {
  const Key* k = find_key(path);
  if (!k) return {};
  toml::table t;
  k->get(s, t);
  const toml::node* n = t.get(k->name);
  return n ? short_toml(*n) : std::string{};
}

std::string case_template() {
  std::ostringstream os;
  os << "# A complete smawave case file: every key with its default (smawave keys --template).\n"
        "# Units are spelled in the key names; SI inside the program. Delete what you do not change.\n"
        "title = \"my scene\"\n";
  std::string table;
  for (const auto& k : key_infos()) {
    const auto dot = k.path.find('.');
    const std::string tab = k.path.substr(0, dot), name = k.path.substr(dot + 1);
    if (tab != table) {
      os << "\n[" << tab << "]\n";
      table = tab;
    }
    os << "# " << k.description << " (" << k.type << (k.unit.empty() ? "" : ", " + k.unit) << ")";
    if (!k.choices.empty() && k.choices.size() <= 8) {
      std::string list;
      for (const auto& c : k.choices) list += (list.empty() ? "" : " | ") + c;
      os << ": " << list;
    }
    os << "\n";
    // The loading history has no default: an example (the elastic load of Fig. 12).
    if (k.path == "loading.times_ms") { os << "times_ms = [0.0]  # example\n"; continue; }
    if (k.path == "loading.values_MPa") { os << "values_MPa = [150.0]  # example\n"; continue; }
    if (k.path == "loading.values_m_per_s") { os << "# values_m_per_s = [1.0]  # for kind = \"velocity\"\n"; continue; }
    if (k.default_text.empty()) { os << "# " << name << " =\n"; continue; }
    if (k.default_text == "\"\"" || k.default_text == "[]") {
      os << name << " = " << k.default_text << "  # empty: the default described above\n";
      continue;
    }
    os << name << " = " << k.default_text << "\n";
  }
  return os.str();
}

std::vector<std::string> known_keys() {
  std::vector<std::string> out;
  for (const auto& k : schema()) out.push_back(k.path());
  return out;
}

namespace {

void check_unknown_keys(const toml::table& root, const Origins& o) {
  std::vector<std::string> tables, all = known_keys();
  for (const auto& k : schema())
    if (std::find(tables.begin(), tables.end(), k.table) == tables.end()) tables.push_back(k.table);
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (std::find(meta_keys().begin(), meta_keys().end(), key) != meta_keys().end()) continue;
    if (!v.is_table()) {
      if (std::find(tables.begin(), tables.end(), key) != tables.end())
        o.fail(key, node_text(v), "expected a table [" + key + "]");
      auto near = nearest(key, all);
      if (near.empty()) near = nearest(key, meta_keys());
      o.fail(key, node_text(v), "unknown key" + (near.empty() ? std::string{} : "; did you mean " + near + "?"));
    }
    if (std::find(tables.begin(), tables.end(), key) == tables.end()) {
      const auto near = nearest(key, tables);
      throw InputError(o.where(key), key, "{table}",
                       "unknown table" + (near.empty() ? std::string{} : "; did you mean [" + near + "]?"));
    }
    for (auto&& [sk, sv] : *v.as_table()) {
      const std::string path = key + "." + std::string(sk.str());
      if (find_key(path)) continue;
      std::vector<std::string> same_table;
      for (const auto& kk : schema())
        if (kk.table == key) same_table.push_back(kk.path());
      auto near = nearest(path, same_table);
      if (near.empty()) near = nearest(path, all);
      o.fail(path, node_text(sv), "unknown key" + (near.empty() ? std::string{} : "; did you mean " + near + "?"));
    }
  }
}

std::string list_text(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Checks that involve more than one key, or one key and the solver that reads it. Every option
// is checked here, at load, under its real key, so solvers receive values they can use.
void validate(const Scene& s, const Origins& o) {
  auto fail = [&](const std::string& key, double v, const std::string& why) {
    o.fail(key, fmt::format("{:g}", v), why);
  };
  const auto& m = s.material;
  if (m.sigma_f0_tr < m.sigma_s0_tr)
    fail("material.sigma_f0_tr_MPa", units::Pa_to_MPa(m.sigma_f0_tr),
         fmt::format("must not be below sigma_s0_tr_MPa = {:g}", units::Pa_to_MPa(m.sigma_s0_tr)));
  if (s.rod.cfl > 1.0 && !s.solver.force_dt)
    fail("rod.cfl", s.rod.cfl, "must be at most 1 (set solver.force_dt = true for stability studies)");
  for (double t : s.output.profile_times)
    if (t > s.output.end_time * (1 + 1e-12))
      fail("output.profile_times_ms", units::s_to_ms(t),
           fmt::format("output time is past end_time_ms = {:g}", units::s_to_ms(s.output.end_time)));
  for (double g : s.output.gauges)
    if (g > s.rod.length * (1 + 1e-12))
      fail("output.gauges_m", g, fmt::format("gauge is outside the rod (length_m = {:g})", s.rod.length));
  for (std::size_t i = 1; i < s.output.profile_times.size(); ++i)
    if (!(s.output.profile_times[i] > s.output.profile_times[i - 1]))
      fail("output.profile_times_ms", units::s_to_ms(s.output.profile_times[i]), "times must increase strictly");
  if (s.output.profile_points == 1)
    fail("output.profile_points", 1, "must be 0 (one sample per cell) or at least 2");
  if (s.output.xt_columns == 1)
    fail("output.xt_columns", 1, "must be 0 (automatic) or at least 2");
  if (s.output.fields == "none" && s.output.field_interval > 0.0)
    fail("output.field_interval_ms", units::s_to_ms(s.output.field_interval),
         "only with output.fields = \"hdf5\" (output.fields is \"none\")");
  if (s.output.field_interval > s.output.end_time * (1 + 1e-12))
    fail("output.field_interval_ms", units::s_to_ms(s.output.field_interval),
         fmt::format("is past end_time_ms = {:g} (no snapshot after t = 0)", units::s_to_ms(s.output.end_time)));
  if (s.output.fields == "hdf5" && s.solver.rod == "reference")
    o.fail("output.fields", "\"hdf5\"",
           "the exact reference has no cells or particles to write; full fields are for solver.rod = mpm or mol");
  // Integrator choices against their registries.
  const auto& po = s.solver.point;
  if (!po.butcher_table.empty()) {
    const bool dirk = s.solver.point_integrator == "arkode-dirk", erk = s.solver.point_integrator == "arkode-erk";
    if (!dirk && !erk)
      o.fail("solver.butcher_table", po.butcher_table,
             "only arkode-dirk and arkode-erk take a Butcher table (solver.point_integrator = " +
                 s.solver.point_integrator + ")");
    const auto& names = arkode_table_names(dirk);
    if (std::find(names.begin(), names.end(), po.butcher_table) == names.end()) {
      const std::string near = nearest(po.butcher_table, names);
      o.fail("solver.butcher_table", po.butcher_table,
             fmt::format("unknown {} table{} (known: {})", dirk ? "DIRK" : "ERK",
                         near.empty() ? "" : "; did you mean \"" + near + "\"?", list_text(names)));
    }
  }
  if (po.order != 0 && (po.order < 2 || po.order > 5)) fail("solver.order", po.order, "must be 0 (default) or 2..5");
  if (s.solver.mol_order != 0 && (s.solver.mol_order < 2 || s.solver.mol_order > 5))
    fail("solver.mol_order", s.solver.mol_order, "must be 0 (default) or 2..5");
  // The point path.
  if (s.point.control == "strain" && !(std::abs(s.point.strain_max) > 0.0))
    fail("point.strain_max", s.point.strain_max, "must be nonzero for control = \"strain\"");
  if (s.point.control == "stress" && !(std::abs(s.point.stress_max) > 0.0))
    fail("point.stress_max_MPa", units::Pa_to_MPa(s.point.stress_max), "must be nonzero for control = \"stress\"");
  // The rod solvers' own requirements.
  const auto& r = s.rod;
  if (s.solver.rod == "mpm") {
    if (r.particles_per_cell > 16) fail("rod.particles_per_cell", r.particles_per_cell, "must be in 1..16");
    if (s.solver.mpm_shape == "gimp" && r.particles_per_cell < 2)
      fail("rod.particles_per_cell", r.particles_per_cell,
           "GIMP (solver.mpm_shape) needs at least 2 particles per cell (particle size <= cell size / 2)");
    if (s.solver.mpm_traction_layers > r.cells)
      fail("solver.mpm_traction_layers", s.solver.mpm_traction_layers,
           fmt::format("must be at most rod.cells = {}", r.cells));
  }
  if (s.solver.rod == "mol" && r.cells < 2) fail("rod.cells", r.cells, "the MOL rod needs at least 2 cells");
  if (s.solver.rod == "mol" && s.solver.mol_integrator == "split" && s.material.rate_source == RateSource::local)
    o.fail("solver.mol_integrator", "split",
           "the split relaxation runs at zero strain rate and needs material.rate_source = \"nominal\" (use imex or bdf)");
  const auto& h = s.loading.history;
  const std::string values_key =
      s.loading.kind == LoadKind::traction ? "loading.values_MPa" : "loading.values_m_per_s";
  if (s.solver.rod == "reference" && !h.empty()) {
    if (h.max_abs() == 0.0) o.fail(values_key, "0", "the reference needs a nonzero load");
    bool pos = false, neg = false;
    for (double v : h.values()) (v > 0.0 ? pos : neg) |= v != 0.0;
    if (pos && neg)
      o.fail(values_key, "", "the reference covers monotone loading in one direction only (mixed signs)");
  }
}

LoadedCase load_table(toml::table root, Origins& origins, const std::vector<std::string>& overrides,
                      const SceneEdit& edit) {
  const std::string& file = origins.file;
  origins.root = &root;
  for (const auto& o : overrides) apply_override(root, o, origins);
  check_unknown_keys(root, origins);
  // A rod scene (one with a [loading] history) says how long it runs; a point path does not need it.
  if (root.get("loading") && !root["output"]["end_time_ms"])
    throw InputError(file, "output.end_time_ms", "", "missing required key (a rod scene says how long it runs)");
  if (!root.get("material") || !root["material"]["preset"])
    throw InputError(file, "material.preset", "", "missing required key (niti-tension or niti-compression)");

  LoadedCase out;
  Scene& s = out.scene;
  s.source = file;
  {
    auto slash = file.find_last_of('/');
    std::string stem = file.substr(slash == std::string::npos ? 0 : slash + 1);
    if (auto dot = stem.rfind(".toml"); dot != std::string::npos) stem = stem.substr(0, dot);
    s.name = stem;
  }
  if (auto t = root["title"].value<std::string>()) s.title = *t;
  LoadingScratch scratch;
  g_loading = &scratch;
  try {
    for (const auto& k : schema()) {
      const toml::node* n = root.at_path(k.path()).node();
      if (n) k.set(s, *n);
    }
  } catch (const KeyError& e) {
    g_loading = nullptr;
    origins.fail(e.key, e.value, e.reason);
  }
  g_loading = nullptr;
  if (root.get("loading")) {
    if (!scratch.have_times) throw InputError(file, "loading.times_ms", "", "missing required key");
    if (!scratch.have_values)
      throw InputError(file, s.loading.kind == LoadKind::traction ? "loading.values_MPa" : "loading.values_m_per_s",
                       "", "missing required key");
    if (scratch.times.size() != scratch.values.size())
      throw InputError(file, scratch.values_key, fmt::format("{} values", scratch.values.size()),
                       fmt::format("must have as many values as loading.times_ms ({})", scratch.times.size()));
    s.loading.history = History(scratch.times, scratch.values, scratch.ramp);
  }
  // The point path runs in the direction of strain_max.
  if (s.output.profile_times.empty()) s.output.profile_times = {s.output.end_time};
  if (s.output.gauges.empty())
    s.output.gauges = {0.25 * s.rod.length, 0.5 * s.rod.length, 0.75 * s.rod.length};
  // solver.rtol also sets the point integrator's, unless point_rtol is given.
  if (!root.at_path("solver.point_rtol").node() && root.at_path("solver.rtol").node())
    s.solver.point.rtol = s.solver.rtol;
  if (edit) edit(s);  // typed edits: after every override, before the checks and the resolved scene
  validate(s, origins);

  // The resolved scene: every schema key with its value.
  toml::table resolved;
  for (const char* mk : {"title", "description", "figure"})
    if (auto n = root.get(mk)) resolved.insert(mk, *n);
  for (const auto& k : schema()) {
    if (!resolved.get(k.table)) resolved.insert(k.table, toml::table{});
    k.get(s, *resolved.get(k.table)->as_table());
  }
  std::ostringstream ts, js;
  ts << toml::toml_formatter{resolved};
  js << toml::json_formatter{resolved};
  out.resolved_toml = ts.str();
  out.resolved_json = js.str();
  return out;
}

}  // namespace

LoadedCase load_case(const std::string& path, const std::vector<std::string>& overrides, const SceneEdit& edit) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "", "is a folder, not a case file (give a .toml file, e.g. cases/fig10_three_wave.toml)");
  if (!std::ifstream(path, std::ios::binary)) throw InputError(path, "", "", "cannot read the file (does it exist?)");
  const auto text = read_text_file(path);
  if (!text) throw InputError(path, "", "", "cannot read the file");
  return load_case_text(*text, path, overrides, edit);
}

LoadedCase load_case_text(const std::string& text, const std::string& name,
                          const std::vector<std::string>& overrides, const SceneEdit& edit) {
  toml::table root = parse_toml(text, name);  // the one TOML reader (io/toml_read.hpp)
  Origins origins;
  origins.file = name;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) origins.lines.push_back(line);
  return load_table(std::move(root), origins, overrides, edit);
}

}  // namespace smawave::io
