#pragma once
// Boost.Test printing of smawave value types.
#include <ostream>

#include "smawave/material/model.hpp"

namespace smawave {
inline std::ostream& operator<<(std::ostream& os, Stage s) { return os << stage_name(s); }
}  // namespace smawave
