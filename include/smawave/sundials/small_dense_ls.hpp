#pragma once
// A dense direct SUNLinearSolver for a point's 6 x 6 Newton matrix (SUNDenseMatrix): SUNDIALS'
// SUNLinSol_Dense with its size fixed at compile time. The LU (SUNDlsMat_denseGETRF) and the
// solve (SUNDlsMat_denseGETRS) do the same operations in the same order on the same column-major
// data, so results are the same bit for bit; the loops unroll instead of walking column
// pointers. Sizes other than 6 get SUNLinSol_Dense itself. use_small_dense_ops does the same
// for the matrix operations of the linear-solver setup. Measured (docs/perf/point.md): the
// two routines were 18 % of a per-point cvode-bdf MPM run.
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace smawave::sundials {

// Null if out of memory (as SUNLinSol_Dense); owned by the caller (SUNLinSolFree).
SUNLinearSolver small_dense_solver(N_Vector y, SUNMatrix A, SUNContext ctx);

// A 6 x 6 SUNDenseMatrix's zero, copy, scale-add-identity and clone operations with the size
// fixed (the same element operations as SUNDIALS'); other matrices are left alone.
void use_small_dense_ops(SUNMatrix A) noexcept;

}  // namespace smawave::sundials
