#pragma once
// The case schema (private to src/config): every key with its type, unit, default and check.
// One file per table adds its keys (keys_material.cpp, keys_rod.cpp, keys_solver.cpp,
// keys_output.cpp); schema.cpp assembles them in the order `smawave keys` prints them. Reading
// walks the schema (so that material.preset is applied before the material overrides); unknown
// keys are found by walking the file (load.cpp). Writing the resolved scene walks the schema again.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "smawave/config/case.hpp"

namespace smawave::config::detail {

enum class Type { number, integer, boolean, string, number_array };

// A check returns an empty string when the value is acceptable, else the reason.
using NumCheck = std::function<std::string(double)>;

struct Key {
  std::string table, name;
  Type type;
  std::string doc;  // "unit, meaning" for `smawave keys` and docs
  std::function<void(Scene&, const toml::node&)> set;
  std::function<void(const Scene&, toml::table&)> get;  // writes the resolved value
  std::vector<std::string> choices = {};  // the registry's names for a choice key
  std::string path() const { return table + "." + name; }
};

// Thrown inside setters without the file name; the loader adds where the value came from.
struct KeyError {
  std::string key, value, reason;
};

std::string positive(double v);
std::string nonnegative(double v);
std::string any_value(double);
std::string poisson(double v);

std::string node_text(const toml::node& n);
double as_number(const toml::node& n, bool& ok);
// An array of finite numbers (a single number counts as a one-element array), each checked and scaled.
std::vector<double> read_numbers(const toml::node& n, const std::string& path, double scale,
                                 const NumCheck& check, bool allow_scalar = true);
// Items of a separated list, blanks trimmed, empty items dropped.
std::vector<std::string> split_list(const std::string& s, char sep);

using RefD = std::function<double&(Scene&)>;
Key number(std::string tab, std::string name, std::string doc, RefD ref, double scale, NumCheck check = any_value);
Key integer(std::string tab, std::string name, std::string doc, std::function<int&(Scene&)> ref, int min_value,
            int max_value = 100000000);
Key boolean(std::string tab, std::string name, std::string doc, std::function<bool&(Scene&)> ref);
// A string key; with `allowed`, one of those names (the message lists them and the nearest).
Key text(std::string tab, std::string name, std::string doc, std::function<std::string&(Scene&)> ref,
         std::vector<std::string> allowed);
Key number_array(std::string tab, std::string name, std::string doc,
                 std::function<std::vector<double>&(Scene&)> ref, double scale, NumCheck check = any_value);

// The index of the node's string in `allowed`; throws KeyError "unknown value (known: ...)".
std::size_t choose(const toml::node& n, const std::string& path, const std::vector<std::string>& allowed);

// A choice key read into an enum through its registry (entries with .id and .name): the case
// file spells a name, the scene holds the id, the resolved scene prints the name back.
template <class Entry, class Id>
Key choice(std::string tab, std::string name, std::string doc, std::function<Id&(Scene&)> ref,
           std::span<const Entry> registry) {
  Key k{tab, name, Type::string, std::move(doc), {}, {}};
  std::vector<Id> ids;
  for (const auto& e : registry) {
    ids.push_back(e.id);
    k.choices.emplace_back(e.name);
  }
  const std::string path = tab + "." + name;
  const auto names = k.choices;
  k.set = [ref, ids, names, path](Scene& s, const toml::node& n) { ref(s) = ids[choose(n, path, names)]; };
  k.get = [ref, ids, names, name](const Scene& s, toml::table& t) {
    const Id v = ref(const_cast<Scene&>(s));
    for (std::size_t i = 0; i < ids.size(); ++i)
      if (ids[i] == v) t.insert_or_assign(name, names[i]);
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
extern thread_local LoadingScratch* g_loading;

// The keys of each table, in the order they are read and printed.
void add_material_keys(std::vector<Key>& k);
void add_rod_keys(std::vector<Key>& k);  // [physics], [rod], [loading]
void add_solver_keys(std::vector<Key>& k);
void add_output_keys(std::vector<Key>& k);  // [point], [output], [limits], [calibration]

const std::vector<Key>& schema();
const Key* find_key(const std::string& path);
// Top-level keys that describe a scene without changing it.
const std::vector<std::string>& meta_keys();
// A TOML value in its shortest form (0.3, not 0.29999999999999999; 53453.0 stays a float).
std::string short_toml(const toml::node& n);

}  // namespace smawave::config::detail
