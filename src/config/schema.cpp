// The schema assembled from its tables, and what `smawave keys` and `--template` print.
#include <sstream>

#include <fmt/format.h>

#include "smawave/core/text.hpp"
#include "schema.hpp"

namespace smawave::config {

namespace detail {

const std::vector<Key>& schema() {
  static const std::vector<Key> keys = [] {
    std::vector<Key> k;
    add_material_keys(k);
    add_rod_keys(k);
    add_solver_keys(k);
    add_output_keys(k);
    return k;
  }();
  return keys;
}

const std::vector<std::string>& meta_keys() {
  static const std::vector<std::string> k{"title", "description", "figure"};
  return k;
}

const Key* find_key(const std::string& path) {
  for (const auto& k : schema())
    if (k.path() == path) return &k;
  return nullptr;
}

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

}  // namespace detail

using namespace detail;

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  return nearest_name(word, candidates);
}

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

}  // namespace smawave::config
