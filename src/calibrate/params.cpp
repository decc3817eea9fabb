// Parameters (case keys with bounds) and targets (QUANTITY=VALUE[+-SIGMA]) of the calibrate
// layer, and the case source every evaluation reloads with the parameters as --set overrides.
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "smawave/calibrate/calibrate.hpp"
#include "smawave/core/error.hpp"

namespace smawave::calibrate {

io::LoadedCase CaseSource::load(const std::vector<std::string>& extra) const {
  std::vector<std::string> all = sets;
  all.insert(all.end(), extra.begin(), extra.end());
  return path.empty() ? io::load_case_text(text, name, all) : io::load_case(path, all);
}

std::string override_of(const std::string& key, double value) {
  std::string v = fmt::format("{}", value);
  if (v.find_first_of(".eEn") == std::string::npos) v += ".0";  // a float, not an integer
  return key + "=" + v;
}

namespace {

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(out);
}

std::string trim(std::string s) {
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

std::vector<Parameter> parse_parameters(const std::vector<std::string>& specs, const io::LoadedCase& lc) {
  std::vector<Parameter> out;
  const auto infos = io::key_infos();
  for (const auto& raw : specs) {
    const std::string spec = trim(raw);
    Parameter p;
    const auto c1 = spec.find(':');
    p.key = spec.substr(0, c1);
    const io::KeyInfo* info = nullptr;
    for (const auto& k : infos)
      if (k.path == p.key) info = &k;
    if (!info) {
      const std::string near = io::nearest(p.key, io::known_keys());
      throw InputError("--params", p.key, spec,
                       near.empty() ? "not a case key (smawave keys lists them)" : "not a case key; did you mean " + near + "?");
    }
    if (info->type != "number")
      throw InputError("--params", p.key, spec, "a parameter must be a number key (this one is " + info->type + ")");
    for (const auto& q : out)
      if (q.key == p.key) throw InputError("--params", p.key, spec, "given twice");
    p.unit = info->unit;
    if (!parse_double(io::key_value_text(lc.scene, p.key), p.value))
      throw InputError("--params", p.key, spec, "the scene has no numeric value for this key");
    if (c1 != std::string::npos) {
      const auto c2 = spec.find(':', c1 + 1);
      if (c2 == std::string::npos || !parse_double(spec.substr(c1 + 1, c2 - c1 - 1), p.lo) ||
          !parse_double(spec.substr(c2 + 1), p.hi) || !(p.lo < p.hi))
        throw InputError("--params", p.key, spec, "expected KEY or KEY:LO:HI with numbers LO < HI");
      if (!(p.value > p.lo && p.value < p.hi))
        throw InputError("--params", p.key, spec,
                         fmt::format("the scene's value {} lies outside the bounds ({}, {})", p.value, p.lo, p.hi));
      p.bounded = true;
    } else {
      p.positive = p.value > 0.0;
    }
    out.push_back(p);
  }
  if (out.empty()) throw InputError("--params", "--params", "", "name at least one parameter (a case key)");
  return out;
}

const Quantity* find(const Quantities& q, const std::string& name) {
  for (const auto& x : q)
    if (x.name == name) return &x;
  return nullptr;
}

Target parse_target(const std::string& raw, const std::string& where) {
  const std::string spec = trim(raw);
  Target t;
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(where, spec, "", "expected QUANTITY=VALUE[+-SIGMA], e.g. speed:austenite_elastic=3200+-50");
  t.quantity = trim(spec.substr(0, eq));
  std::string rest = trim(spec.substr(eq + 1));
  const auto pm = rest.find("+-");
  const std::string value = trim(rest.substr(0, pm));
  if (!parse_double(value, t.value))
    throw InputError(where, t.quantity, rest, "expected a number after '=' (QUANTITY=VALUE[+-SIGMA])");
  if (pm != std::string::npos) {
    if (!parse_double(trim(rest.substr(pm + 2)), t.sigma) || !(t.sigma > 0.0))
      throw InputError(where, t.quantity, rest, "the uncertainty after '+-' must be a positive number");
    t.sigma_given = true;
  } else {
    t.sigma = 1e-3 * std::abs(t.value);
    if (!(t.sigma > 0.0))
      throw InputError(where, t.quantity, rest, "a target of 0 needs its uncertainty (VALUE+-SIGMA)");
  }
  return t;
}

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + sep) {
    if (c != sep) {
      cur += c;
      continue;
    }
    if (!trim(cur).empty()) out.push_back(trim(cur));
    cur.clear();
  }
  return out;
}
}  // namespace

Question calibration_question(const io::LoadedCase& lc, const std::vector<std::string>& param_specs,
                              const std::vector<std::string>& target_specs) {
  Question q;
  q.params = param_specs.empty() ? split(lc.scene.calibration.params, ',') : param_specs;
  if (target_specs.empty())
    for (const auto& t : split(lc.scene.calibration.targets, ';'))
      q.targets.push_back(parse_target(t, lc.scene.source + ": calibration.targets"));
  for (const auto& t : target_specs) q.targets.push_back(parse_target(t));
  return q;
}

}  // namespace smawave::calibrate
