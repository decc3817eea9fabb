#pragma once
// The case loader moved to the config layer (include/smawave/config/case.hpp). These aliases keep
// the io:: spelling that the workflows, the Python module and the tests use.
#include "smawave/config/case.hpp"

namespace smawave::io {
using config::case_template;
using config::key_infos;
using config::key_value_text;
using config::KeyInfo;
using config::known_keys;
using config::load_case;
using config::load_case_text;
using config::LoadedCase;
using config::nearest;
using config::SceneEdit;
}  // namespace smawave::io
