// The one TOML reader (include/smawave/config/toml.hpp).
#include "smawave/config/toml.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "smawave/core/error.hpp"

namespace smawave::config {

toml::table parse_toml(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name, fmt::format("line {}, column {}", e.source().begin.line, e.source().begin.column),
                     "", fmt::format("TOML syntax error: {}", e.description()));
  }
}

std::optional<std::string> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return buf.str();
}

std::optional<double> toml_number(const toml::node& n) {
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  if (auto f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

std::string read_case_text(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "", "is a folder, not a case file (give a .toml file, e.g. cases/fig10_three_wave.toml)");
  if (!std::ifstream(path, std::ios::binary)) throw InputError(path, "", "", "cannot read the file (does it exist?)");
  const auto text = read_text_file(path);
  if (!text) throw InputError(path, "", "", "cannot read the file");
  return *text;
}

}  // namespace smawave::config
