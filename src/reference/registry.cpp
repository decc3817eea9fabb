// The registry of the reference's backbones (include/smawave/reference/reference.hpp).
#include "smawave/reference/reference.hpp"

namespace smawave {

namespace {
constexpr NamedChoice<Backbone> kBackbones[] = {{Backbone::driven, "driven"},
                                                {Backbone::rate_independent, "rate_independent"}};
}  // namespace

std::span<const NamedChoice<Backbone>> backbones() { return kBackbones; }
std::string name_of(Backbone b) { return name_of(backbones(), b); }

}  // namespace smawave
