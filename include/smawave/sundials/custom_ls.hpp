#pragma once
// A custom SUNLinearSolver whose content is a C++ object: the shell and the content made
// together, and the free operation that deletes both (the small dense solver of the point
// integrators, small_dense_ls.hpp; the MOL rod's block solver, src/rod/mol/block_solver.cpp).
// The caller sets the other operations.
#include <sundials/sundials_linearsolver.h>

#include <new>

namespace smawave::sundials {

// Null if out of memory; the content is value-initialised. Owned by the caller (SUNLinSolFree).
template <class Content>
SUNLinearSolver new_linear_solver(SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->content = new (std::nothrow) Content{};
  if (!S->content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->ops->free = [](SUNLinearSolver s) -> int {
    if (!s) return SUNLS_SUCCESS;
    delete static_cast<Content*>(s->content);
    s->content = nullptr;
    SUNLinSolFreeEmpty(s);
    return SUNLS_SUCCESS;
  };
  return S;
}

}  // namespace smawave::sundials
