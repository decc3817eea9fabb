// Names of the reference's backbones (include/smawave/reference/reference.hpp); the table, with
// its make column, is in backbone.cpp beside the builders.
#include "smawave/reference/reference.hpp"

namespace smawave {

std::string name_of(Backbone b) { return name_of(backbones(), b); }

}  // namespace smawave
