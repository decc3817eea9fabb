#pragma once
// SUNDIALS at the boundary of the MOL rod: move-only RAII owners for the context, serial vectors,
// linear solvers and integrator memories, and the one place where a return flag becomes a
// smawave::SolverError (function, flag, flag name, time).
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <arkode/arkode_mristep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <cstdlib>
#include <string>
#include <utility>

#include "smawave/core/error.hpp"
#include "fast_nvector.hpp"

namespace smawave::mol {

// Which flag-name table a failed call is looked up in.
enum class Family { arkstep, erkstep, mristep, cvode, other };

inline std::string flag_name(Family f, int flag) {
  char* s = nullptr;
  switch (f) {
    case Family::arkstep: s = ARKStepGetReturnFlagName(flag); break;
    case Family::erkstep: s = ERKStepGetReturnFlagName(flag); break;
    case Family::mristep: s = MRIStepGetReturnFlagName(flag); break;
    case Family::cvode: s = CVodeGetReturnFlagName(flag); break;
    case Family::other: return "flag " + std::to_string(flag);
  }
  std::string out = s ? s : "unknown";
  std::free(s);  // the *GetReturnFlagName functions malloc their answer
  return out;
}

// Throws SolverError when flag < 0 (SUNDIALS failures are negative; positive values are
// warnings or "root found"/"tstop reached" and are returned to the caller).
inline int check(int flag, Family fam, const std::string& solver, const char* function, double t,
                 const std::string& detail = {}) {
  if (flag < 0) throw SolverError(solver, function, flag, flag_name(fam, flag), t, detail);
  return flag;
}

// A constructor that returns NULL on failure.
template <class P>
P* check_ptr(P* p, const std::string& solver, const char* function) {
  if (!p) throw SolverError(solver, function, -1, "NULL", 0.0, "allocation failed");
  return p;
}

class Context {
 public:
  Context() {
    if (SUNContext_Create(nullptr, &ctx_) != 0)
      throw SolverError("mol", "SUNContext_Create", -1, "failure", 0.0);
  }
  ~Context() { if (ctx_) SUNContext_Free(&ctx_); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  operator SUNContext() const noexcept { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

class Vector {
 public:
  Vector() = default;
  Vector(sunindextype n, SUNContext ctx)
      : v_(check_ptr(N_VNew_Serial(n, ctx), "mol", "N_VNew_Serial")) {
    use_fast_ops(v_);  // and every clone the integrators make of it
  }
  ~Vector() { if (v_) N_VDestroy(v_); }
  Vector(Vector&& o) noexcept : v_(std::exchange(o.v_, nullptr)) {}
  Vector& operator=(Vector&& o) noexcept { std::swap(v_, o.v_); return *this; }
  operator N_Vector() const noexcept { return v_; }
  double* data() const noexcept { return N_VGetArrayPointer(v_); }
  sunindextype size() const noexcept { return N_VGetLength(v_); }

 private:
  N_Vector v_ = nullptr;
};

class LinearSolver {
 public:
  LinearSolver() = default;
  explicit LinearSolver(SUNLinearSolver s) : s_(s) {}
  ~LinearSolver() { if (s_) SUNLinSolFree(s_); }
  LinearSolver(LinearSolver&& o) noexcept : s_(std::exchange(o.s_, nullptr)) {}
  LinearSolver& operator=(LinearSolver&& o) noexcept { std::swap(s_, o.s_); return *this; }
  operator SUNLinearSolver() const noexcept { return s_; }

 private:
  SUNLinearSolver s_ = nullptr;
};

// Integrator memory, freed by the matching *Free function.
template <void (*Free)(void**)>
class Memory {
 public:
  Memory() = default;
  explicit Memory(void* m) : m_(m) {}
  ~Memory() { if (m_) Free(&m_); }
  Memory(Memory&& o) noexcept : m_(std::exchange(o.m_, nullptr)) {}
  Memory& operator=(Memory&& o) noexcept { std::swap(m_, o.m_); return *this; }
  void* get() const noexcept { return m_; }

 private:
  void* m_ = nullptr;
};
using ArkMemory = Memory<ARKStepFree>;
using ErkMemory = Memory<ERKStepFree>;
using MriMemory = Memory<MRIStepFree>;
using CvodeMemory = Memory<CVodeFree>;

class InnerStepper {
 public:
  InnerStepper() = default;
  explicit InnerStepper(MRIStepInnerStepper s) : s_(s) {}
  ~InnerStepper() { if (s_) MRIStepInnerStepper_Free(&s_); }
  InnerStepper(const InnerStepper&) = delete;
  InnerStepper& operator=(const InnerStepper&) = delete;
  MRIStepInnerStepper get() const noexcept { return s_; }

 private:
  MRIStepInnerStepper s_ = nullptr;
};

}  // namespace smawave::mol
