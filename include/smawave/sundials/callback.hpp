#pragma once
// SUNDIALS at the boundary, part 3: no C++ exception crosses into C. Every callback smawave
// hands to SUNDIALS (right-hand sides, Jacobians, root functions, preconditioners, stage
// post-processing, the task-local nonlinear solver) runs its body through a CallbackGuard:
//
//     int rhs(double t, N_Vector y, N_Vector ydot, void* ud) {
//       auto* self = static_cast<Self*>(ud);
//       return self->guard([&] { ...; return 0; });        // an exception: stored, -1 returned
//     }
//
// and the code that called SUNDIALS calls guard.rethrow_if_any() after the call returns, so the
// exception reaches the caller as thrown (deal.II sundials/utilities.h does the same).
#include <exception>
#include <utility>

namespace smawave::sundials {

class CallbackGuard {
 public:
  // Runs body() and returns its flag; an exception is stored and `failed` returned instead
  // (-1: unrecoverable for ARKODE and CVODE; a nonlinear solver passes SUN_NLS_EXT_FAIL).
  template <class Body>
  int operator()(Body&& body, int failed = -1) noexcept {
    try {
      return body();
    } catch (...) {
      error_ = std::current_exception();
      return failed;
    }
  }
  bool pending() const noexcept { return static_cast<bool>(error_); }
  // Throws the stored exception (once) if a callback raised one.
  void rethrow_if_any() {
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  std::exception_ptr error_;
};

}  // namespace smawave::sundials
