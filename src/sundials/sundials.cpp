// The SUNDIALS boundary's non-inline parts: contexts, serial vectors, flag names.
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <arkode/arkode_mristep.h>
#include <cvode/cvode.h>

#include <cstdlib>

#include "smawave/sundials/check.hpp"
#include "smawave/sundials/owners.hpp"

namespace smawave::sundials {

Context make_context(const std::string& solver) {
  SUNContext c = nullptr;
  if (SUNContext_Create(nullptr, &c) != 0 || !c)
    throw SolverError(solver, "SUNContext_Create", -1, "SUN_ERR", 0.0);
  return Context(c);
}

NVector make_serial(sunindextype n, SUNContext ctx, const std::string& solver) {
  NVector v(N_VNew_Serial(n, ctx));
  if (!v) throw SolverError(solver, "N_VNew_Serial", -1, "SUN_ERR_MEM", 0.0);
  return v;
}

std::string flag_name(Family family, int flag) {
  char* s = nullptr;
  switch (family) {
    case Family::arkstep: s = ARKStepGetReturnFlagName(flag); break;
    case Family::erkstep: s = ERKStepGetReturnFlagName(flag); break;
    case Family::mristep: s = MRIStepGetReturnFlagName(flag); break;
    case Family::cvode: s = CVodeGetReturnFlagName(flag); break;
    case Family::other: return "flag " + std::to_string(flag);
  }
  std::string out = s ? s : "UNKNOWN";
  std::free(s);  // the *GetReturnFlagName functions malloc their answer
  return out;
}

}  // namespace smawave::sundials
