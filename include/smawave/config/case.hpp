#pragma once
// Case files (TOML, toml++): read, apply --set overrides, type-check against the schema, convert
// to SI and typed values (enums through their registries), and check every option once, here,
// under its real key and unit; solvers receive the Scene and do not check it again. Every
// failure is an InputError naming the file, the key, the value and the reason. The resolved
// scene (every key, after overrides and defaults) is kept for the manifest.
#include <functional>
#include <string>
#include <vector>

#include "smawave/scene/scene.hpp"

namespace smawave::config {

struct LoadedCase {
  Scene scene;
  std::string resolved_toml;  // every schema key with its resolved value
  std::string resolved_json;  // the same, as JSON (for manifest.json)
};

// Typed edits of the scene (a caller's own values, e.g. the validation suite's job solver):
// applied after every override, then checked with the rest and written into the resolved scene.
using SceneEdit = std::function<void(Scene&)>;

// overrides: "dotted.key=VALUE", VALUE read as a TOML value (a bare word is read as a string).
LoadedCase load_case(const std::string& path, const std::vector<std::string>& overrides = {},
                     const SceneEdit& edit = {});
// The same from TOML text (tests, built-in scenes); `name` stands in for the file name.
LoadedCase load_case_text(const std::string& toml_text, const std::string& name,
                          const std::vector<std::string>& overrides = {}, const SceneEdit& edit = {});

// A loaded scene changed in code (a study's cells, tolerances, integrators): `edit` applied to a
// copy, which is then checked exactly as a loaded scene is (every key's type and range in its
// unit, then the checks across keys). A bad value is an InputError naming "<case> (<who>)",
// the key, the value and the reason.
Scene edit_scene(const Scene& base, const SceneEdit& edit, const std::string& who);

// What `smawave keys` prints: every key with its type, unit, default, choices and description.
struct KeyInfo {
  std::string path;          // "material.E_A_MPa"
  std::string type;          // number | integer | boolean | string | array of numbers
  std::string unit;          // "MPa", "1" for dimensionless, "" where none applies
  std::string default_text;  // the default as TOML ("" where there is none)
  std::vector<std::string> choices;  // a registry's names (choice keys)
  std::string description;
};
std::vector<KeyInfo> key_infos();
// A scene's value of one key, in the key's unit, as TOML text (the schema's own conversion;
// "" for an unknown key). For messages about a resolved scene (io::check_budget).
std::string key_value_text(const Scene& s, const std::string& path);
// A complete commented case file with every default (`smawave keys --template`); it runs as
// it is (with an example load).
std::string case_template();

// Every key the schema knows, as "table.key" (for help and for nearest-key suggestions).
std::vector<std::string> known_keys();
// Levenshtein-nearest of `candidates` to `word` (empty if nothing is reasonably close).
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

// The scene's own choices (their registries; the solvers' are in rod/ and point/).
std::string name_of(FieldFormat f);

}  // namespace smawave::config
