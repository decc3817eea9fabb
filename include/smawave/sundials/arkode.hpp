#pragma once
// Owners of ARKODE objects (see owners.hpp): ARKStep, ERKStep and MRIStep memories, the MRI inner
// stepper and Butcher tables.
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher.h>
#include <arkode/arkode_erkstep.h>
#include <arkode/arkode_mristep.h>

#include "smawave/sundials/owners.hpp"

namespace smawave::sundials {

using ArkMem = Memory<ARKStepFree>;
using ErkMem = Memory<ERKStepFree>;
using MriMem = Memory<MRIStepFree>;

inline void free_inner_stepper(MRIStepInnerStepper s) { MRIStepInnerStepper_Free(&s); }
using InnerStepper = Owner<MRIStepInnerStepper, free_inner_stepper>;

inline void free_butcher(ARKodeButcherTable b) { ARKodeButcherTable_Free(b); }
using ButcherTable = Owner<ARKodeButcherTable, free_butcher>;

}  // namespace smawave::sundials
