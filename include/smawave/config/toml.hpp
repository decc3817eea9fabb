#pragma once
// The one TOML reader of smawave: case files (config/case.hpp) and the validation suite
// (workflows) read their text and parse it here, so that a syntax error reads the same in both:
//   FILE: line L, column C = : TOML syntax error: DESCRIPTION
#include <string>

#include <toml++/toml.h>

namespace smawave::config {

// Parses TOML text; `name` is the file name in messages. Throws InputError on a syntax error.
toml::table parse_toml(const std::string& text, const std::string& name);

// A case file's text. Throws InputError (file, no key) for a folder or an unreadable file.
std::string read_case_text(const std::string& path);

}  // namespace smawave::config
