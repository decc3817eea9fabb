#define BOOST_TEST_MODULE sundials
// The SUNDIALS boundary (include/smawave/sundials/): owners, the flag check with SUNDIALS' own flag
// names, and the callback guard that keeps exceptions out of C.
#include <boost/test/unit_test.hpp>

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>

#include <stdexcept>
#include <string>

#include "smawave/core/error.hpp"
#include "smawave/sundials/callback.hpp"
#include "smawave/sundials/check.hpp"
#include "smawave/sundials/owners.hpp"

using smawave::SolverError;
// SUNDIALS has a C++ namespace ::sundials of its own: name the layer in full.
namespace sundials_layer = smawave::sundials;

BOOST_AUTO_TEST_CASE(flag_names_are_sundials_own) {
  BOOST_TEST(sundials_layer::flag_name(sundials_layer::Family::arkstep, ARK_TOO_MUCH_WORK) == "ARK_TOO_MUCH_WORK");
  BOOST_TEST(sundials_layer::flag_name(sundials_layer::Family::cvode, CV_CONV_FAILURE) == "CV_CONV_FAILURE");
  BOOST_TEST(sundials_layer::flag_name(sundials_layer::Family::other, -7) == "flag -7");
}

BOOST_AUTO_TEST_CASE(check_throws_on_failure_and_returns_warnings) {
  BOOST_TEST(sundials_layer::check(ARK_TSTOP_RETURN, sundials_layer::Family::arkstep, "x", "ARKStepEvolve", 0.0) == ARK_TSTOP_RETURN);
  try {
    sundials_layer::check(ARK_CONV_FAILURE, sundials_layer::Family::arkstep, "arkode-dirk", "ARKStepEvolve", 1e-6);
    BOOST_ERROR("no SolverError");
  } catch (const SolverError& e) {
    BOOST_TEST(e.solver() == "arkode-dirk");
    BOOST_TEST(e.function() == "ARKStepEvolve");
    BOOST_TEST(e.flag() == ARK_CONV_FAILURE);
    BOOST_TEST(e.flag_name() == "ARK_CONV_FAILURE");
    BOOST_TEST(e.time() == 1e-6);
  }
}

BOOST_AUTO_TEST_CASE(guard_stores_and_rethrows_once) {
  sundials_layer::CallbackGuard guard;
  BOOST_TEST(guard([] { return 0; }) == 0);
  BOOST_TEST(!guard.pending());
  const int flag = guard([]() -> int { throw std::runtime_error("inside the callback"); });
  BOOST_TEST(flag == -1);
  BOOST_TEST(guard.pending());
  BOOST_CHECK_THROW(guard.rethrow_if_any(), std::runtime_error);
  BOOST_TEST(!guard.pending());
  BOOST_CHECK_NO_THROW(guard.rethrow_if_any());
  BOOST_TEST(guard([]() -> int { throw 1; }, 7) == 7);  // the caller's failure flag
}

BOOST_AUTO_TEST_CASE(owners_hold_what_they_made) {
  const sundials_layer::Context ctx = sundials_layer::make_context("test");
  BOOST_TEST(static_cast<bool>(ctx));
  const sundials_layer::NVector v = sundials_layer::make_serial(5, ctx.get(), "test");
  BOOST_TEST(v.size() == 5);
  v.data()[4] = 2.5;
  BOOST_TEST(N_VGetArrayPointer(static_cast<N_Vector>(v))[4] == 2.5);
}
