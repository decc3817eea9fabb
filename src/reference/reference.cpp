#include "smawave/reference/reference.hpp"
#include "smawave/core/error.hpp"
// placeholder: implemented by the [reference] issue
namespace smawave { RodResult run_reference(const Scene&) { throw InternalError("reference solver not implemented yet"); } }
