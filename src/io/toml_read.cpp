// The one TOML reader of smawave's input files (include/smawave/io/toml_read.hpp).
#include "smawave/io/toml_read.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "smawave/core/error.hpp"

namespace smawave::io {

std::optional<std::string> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return buf.str();
}

toml::table parse_toml(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name, fmt::format("line {}, column {}", e.source().begin.line, e.source().begin.column), "",
                     fmt::format("TOML syntax error: {}", e.description()));
  }
}

std::optional<double> toml_number(const toml::node& n) {
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  if (auto f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

}  // namespace smawave::io
