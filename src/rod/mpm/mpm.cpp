#include "smawave/rod/mpm.hpp"
#include "smawave/core/error.hpp"
// placeholder: implemented by the [mpm] issue
namespace smawave { RodResult run_mpm(const Scene&) { throw InternalError("mpm solver not implemented yet"); } }
