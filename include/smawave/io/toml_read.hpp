#pragma once
// The one TOML reader of smawave's input files (case files, io/case.cpp; validation suites,
// workflows/validate/plan.cpp): the file's text, and its parse with a syntax error reported as
// an InputError naming the file, "line L, column C" and toml++'s description.
#include <optional>
#include <string>

#include <toml++/toml.h>

namespace smawave::io {

// The whole file, or nullopt when it cannot be read.
std::optional<std::string> read_text_file(const std::string& path);

// toml::parse(text, name); InputError(name, "line L, column C", "", "TOML syntax error: ...").
toml::table parse_toml(const std::string& text, const std::string& name);

// A TOML integer or floating-point value as a double (nullopt for any other node).
std::optional<double> toml_number(const toml::node& n);

}  // namespace smawave::io
