#include "smawave/analysis/fronts.hpp"
#include "smawave/core/error.hpp"
namespace smawave {
std::vector<Wave> measure_waves(const XTField&, const Scene&, const FrontOptions&) { return {}; }
}
