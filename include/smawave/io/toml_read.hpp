#pragma once
// The one TOML reader lives in the config layer (include/smawave/config/toml.hpp); these aliases
// keep the io:: spelling of the workflows (the validation suite's loader).
#include "smawave/config/toml.hpp"

namespace smawave::io {
using config::parse_toml;
using config::read_text_file;
using config::toml_number;
}  // namespace smawave::io
