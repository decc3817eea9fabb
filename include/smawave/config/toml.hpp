#pragma once
// The one TOML reader of smawave: case files (config/case.hpp) and the validation suite
// (workflows) read their text and parse it here, so that a syntax error reads the same in both:
//   FILE: line L, column C = : TOML syntax error: DESCRIPTION
#include <optional>
#include <string>

#include <toml++/toml.h>

namespace smawave::config {

// Parses TOML text; `name` is the file name in messages. Throws InputError on a syntax error.
toml::table parse_toml(const std::string& text, const std::string& name);

// The whole file, or nullopt when it cannot be read.
std::optional<std::string> read_text_file(const std::string& path);

// A TOML integer or floating-point value as a double (nullopt for any other node).
std::optional<double> toml_number(const toml::node& n);

// A case file's text. Throws InputError (file, no key) for a folder or an unreadable file.
std::string read_case_text(const std::string& path);

}  // namespace smawave::config
