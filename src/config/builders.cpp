// The schema's building blocks: value checks, the key builders and their messages.
#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "schema.hpp"
#include "smawave/config/toml.hpp"

namespace smawave::config::detail {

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

double as_number(const toml::node& n, bool& ok) {
  const auto v = toml_number(n);
  ok = v.has_value();
  return v.value_or(0.0);
}

std::size_t choose(const toml::node& n, const std::string& path, const std::vector<std::string>& allowed) {
  auto str = n.as_string();
  if (!str) throw KeyError{path, node_text(n), "expected a string"};
  const std::string v = str->get();
  const auto it = std::find(allowed.begin(), allowed.end(), v);
  if (it != allowed.end()) return static_cast<std::size_t>(it - allowed.begin());
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  const std::string near = nearest(v, allowed);
  throw KeyError{path, node_text(n),
                 fmt::format("unknown value (known: {}){}", list,
                             near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near))};
}

Key number(std::string tab, std::string name, std::string doc, RefD ref, double scale, NumCheck check) {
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
            int min_value, int max_value) {
  Key k{tab, name, Type::integer, std::move(doc), {}, {}};
  const std::string path = tab + "." + name;
  k.set = [ref, min_value, max_value, path](Scene& s, const toml::node& n) {
    auto i = n.as_integer();
    if (!i) throw KeyError{path, node_text(n), "expected an integer"};
    if (i->get() < min_value || i->get() > max_value)
      throw KeyError{path, node_text(n), fmt::format("must be an integer in {}..{}", min_value, max_value)};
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

Key text(std::string tab, std::string name, std::string doc,
         std::function<std::string&(Scene&)> ref, std::vector<std::string> allowed) {
  Key k{tab, name, Type::string, std::move(doc), {}, {}};
  const std::string path = tab + "." + name;
  k.set = [ref, allowed, path](Scene& s, const toml::node& n) {
    if (allowed.empty()) {
      auto str = n.as_string();
      if (!str) throw KeyError{path, node_text(n), "expected a string"};
      ref(s) = str->get();
    } else {
      ref(s) = allowed[choose(n, path, allowed)];
    }
  };
  k.get = [ref, name](const Scene& s, toml::table& t) {
    t.insert_or_assign(name, ref(const_cast<Scene&>(s)));
  };
  k.choices = allowed;
  return k;
}

std::vector<double> read_numbers(const toml::node& n, const std::string& path, double scale, const NumCheck& check,
                                 bool allow_scalar) {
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
                 std::function<std::vector<double>&(Scene&)> ref, double scale, NumCheck check) {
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

}  // namespace smawave::config::detail
