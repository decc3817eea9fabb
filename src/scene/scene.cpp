#include "smawave/scene/scene.hpp"

namespace smawave {
namespace {
constexpr NamedChoice<LoadKind> kLoadKinds[] = {{LoadKind::traction, "traction"}, {LoadKind::velocity, "velocity"}};
}  // namespace
std::span<const NamedChoice<LoadKind>> load_kinds() { return kLoadKinds; }
}  // namespace smawave
