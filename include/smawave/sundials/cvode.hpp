#pragma once
// Owner of CVODE memory (see owners.hpp). The CVODES sensitivities (src/calibrate) include
// cvodes/cvodes.h instead and name their owner sundials::Memory<CVodeFree> the same way.
#include <cvode/cvode.h>

#include "smawave/sundials/owners.hpp"

namespace smawave::sundials {

using CvMem = Memory<CVodeFree>;

}  // namespace smawave::sundials
