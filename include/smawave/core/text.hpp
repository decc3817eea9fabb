#pragma once
// Small text helpers shared by every layer: one CSV quoter, one edit distance, one nearest name.
#include <string>
#include <string_view>
#include <vector>

namespace smawave {

// A CSV field: quoted (with "" for ") when it holds a comma, a quote or a line break; line breaks
// become spaces.
std::string csv_field(std::string_view s);

// Levenshtein distance, case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to word, or "" when none is reasonably close (distance at most
// max(2, |word| / 3)).
std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace smawave
