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

std::string read_case_text(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "", "is a folder, not a case file (give a .toml file, e.g. cases/fig10_three_wave.toml)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "", "cannot read the file (does it exist?)");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "", "cannot read the file");
  return buf.str();
}

}  // namespace smawave::config
