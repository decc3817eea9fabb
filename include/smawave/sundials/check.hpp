#pragma once
// SUNDIALS at the boundary, part 2: the one place where a SUNDIALS return flag becomes a
// smawave::SolverError naming the solver, the function, the flag, the flag's own SUNDIALS name
// (ARKStepGetReturnFlagName, CVodeGetReturnFlagName, ...) and the time reached.
//
// Contract: check() throws when flag < 0 (SUNDIALS failures are negative) and returns the flag
// otherwise (positive values are warnings, "root found" or "tstop reached", for the caller).
// check_ptr() throws when a constructor returned NULL.
#include <string>

#include "smawave/core/error.hpp"

namespace smawave::sundials {

// Which flag-name table a failed call is looked up in; `other`: the text "flag <value>".
enum class Family { arkstep, erkstep, mristep, cvode, other };

// The SUNDIALS name of a return flag ("ARK_CONV_FAILURE", "CV_TOO_MUCH_WORK", ...).
std::string flag_name(Family family, int flag);

inline int check(int flag, Family family, const std::string& solver, const char* function, double t,
                 const std::string& detail = {}) {
  if (flag < 0) throw SolverError(solver, function, flag, flag_name(family, flag), t, detail);
  return flag;
}

// A constructor that returns NULL on failure: SolverError(solver, function, -1, name, 0, detail).
template <class P>
P* check_ptr(P* p, const std::string& solver, const char* function, const char* name = "NULL",
             const char* detail = "allocation failed") {
  if (!p) throw SolverError(solver, function, -1, name, 0.0, detail);
  return p;
}

}  // namespace smawave::sundials
