#pragma once
// One registry per family (point integrators, MOL integrators, limiters, MPM variants, rod
// solvers, presets, Butcher tables): a table of entries, each with at least `id` (an enum value)
// and `name` (what a case file spells). The helpers below are the only way names and ids are
// converted, so that the schema's choices, --help, `smawave keys`, the studies and the tests all
// read the same table. Adding a member to a family is one entry in its table (and its enum value
// and implementation); docs/architecture.md, "How to add".
#include <algorithm>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smawave/core/error.hpp"

namespace smawave {

// The names of a table, in table order (the order `smawave keys` and --help print).
template <class Entry>
std::vector<std::string> names_of(std::span<const Entry> table) {
  std::vector<std::string> out;
  out.reserve(table.size());
  for (const auto& e : table) out.emplace_back(e.name);
  return out;
}

// The names of the entries that satisfy pred(entry) (a trait), in table order.
template <class Entry, class Pred>
std::vector<std::string> names_where(std::span<const Entry> table, Pred pred) {
  std::vector<std::string> out;
  for (const auto& e : table)
    if (pred(e)) out.emplace_back(e.name);
  return out;
}

// The entry called `name`, or nullptr.
template <class Entry>
const Entry* find_entry(std::span<const Entry> table, std::string_view name) {
  const auto it = std::find_if(table.begin(), table.end(), [&](const Entry& e) { return e.name == name; });
  return it == table.end() ? nullptr : &*it;
}

// The entry of `id`; an id without an entry is a bug (every enum value has one).
template <class Entry, class Id>
const Entry& entry_of(std::span<const Entry> table, Id id) {
  const auto it = std::find_if(table.begin(), table.end(), [&](const Entry& e) { return e.id == id; });
  if (it == table.end()) throw InternalError("registry: an enum value without an entry");
  return *it;
}

template <class Entry, class Id>
std::string name_of(std::span<const Entry> table, Id id) {
  return std::string(entry_of(table, id).name);
}

}  // namespace smawave

namespace smawave {

// The entry of a family that has nothing but names (a variant of a solver): {id, name}.
template <class Id>
struct NamedChoice {
  Id id;
  std::string_view name;
};

}  // namespace smawave

namespace smawave {

// The id called `name`; `key` names the option in the message of an unknown name (the names a
// study or a test hands over; case files are checked by the schema, with the nearest name).
template <class Entry>
auto id_of(std::span<const Entry> table, std::string_view name, const std::string& key) -> decltype(table[0].id) {
  if (const Entry* e = find_entry(table, name)) return e->id;
  std::string known;
  for (const auto& e : table) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw InputError("", key, std::string(name), "unknown name (known: " + known + ")");
}

}  // namespace smawave

namespace smawave {

// The id of `name` in Id's registry: registry_of(Id{}) (declared beside each registry) names the
// table, so that code holding a name (a test's data, a study's list) writes
// parse_name<MolLimiter>("vanleer"). Throws InputError for an unknown name.
template <class Id>
Id parse_name(std::string_view name, const std::string& key = "") {
  return id_of(registry_of(Id{}), name, key);
}

}  // namespace smawave
