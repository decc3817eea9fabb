#define BOOST_TEST_MODULE small_dense
// The fixed-size 6 x 6 dense linear solver and matrix operations (small_dense_ls.hpp) against
// SUNDIALS' own SUNLinSol_Dense and SUNDenseMatrix operations: the same bits.
#include <boost/test/unit_test.hpp>

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstring>
#include <random>

#include "smawave/sundials/owners.hpp"
#include "smawave/sundials/small_dense_ls.hpp"

namespace sl = smawave::sundials;

namespace {
constexpr int kN = 6;

struct Pair {
  sl::Context ctx = sl::make_context();
  sl::NVector y{N_VNew_Serial(kN, ctx.get())}, x1{N_VNew_Serial(kN, ctx.get())}, x2{N_VNew_Serial(kN, ctx.get())},
      b{N_VNew_Serial(kN, ctx.get())};
  sl::Matrix A1{SUNDenseMatrix(kN, kN, ctx.get())}, A2{SUNDenseMatrix(kN, kN, ctx.get())};
  sl::LinSol ref{SUNLinSol_Dense(y.get(), A1.get(), ctx.get())}, fast{sl::small_dense_solver(y.get(), A2.get(), ctx.get())};
};

bool same_bits(const double* a, const double* b, int n) { return std::memcmp(a, b, sizeof(double) * n) == 0; }
}  // namespace

BOOST_AUTO_TEST_CASE(solves_like_sunlinsol_dense_bit_for_bit) {
  Pair p;
  sl::use_small_dense_ops(p.A2.get());
  BOOST_TEST(SUNLinSolGetType(p.fast.get()) == SUNLINEARSOLVER_DIRECT);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution sparse(0.4);
  for (int trial = 0; trial < 200; ++trial) {
    // A Newton-matrix-like I - gamma J with zero rows and columns, as the law's Jacobians have.
    double* a1 = SUNDenseMatrix_Data(p.A1.get());
    for (int i = 0; i < kN * kN; ++i) a1[i] = sparse(rng) ? 0.0 : u(rng) * 1e3;
    SUNMatScaleAddI(-0.37, p.A1.get());
    BOOST_REQUIRE(SUNMatCopy(p.A1.get(), p.A2.get()) == SUNMAT_SUCCESS);  // SUNDIALS' copy
    BOOST_TEST(same_bits(a1, SUNDenseMatrix_Data(p.A2.get()), kN * kN));
    double* bd = N_VGetArrayPointer(p.b.get());
    for (int i = 0; i < kN; ++i) bd[i] = u(rng);
    const int f1 = SUNLinSolSetup(p.ref.get(), p.A1.get()), f2 = SUNLinSolSetup(p.fast.get(), p.A2.get());
    BOOST_TEST(f1 == f2);
    BOOST_TEST(SUNLinSolLastFlag(p.ref.get()) == SUNLinSolLastFlag(p.fast.get()));
    if (f1 != SUNLS_SUCCESS) continue;
    BOOST_TEST(same_bits(a1, SUNDenseMatrix_Data(p.A2.get()), kN * kN));  // the same LU factors
    BOOST_TEST(SUNLinSolSolve(p.ref.get(), p.A1.get(), p.x1.get(), p.b.get(), 0.0) == SUNLS_SUCCESS);
    BOOST_TEST(SUNLinSolSolve(p.fast.get(), p.A2.get(), p.x2.get(), p.b.get(), 0.0) == SUNLS_SUCCESS);
    BOOST_TEST(same_bits(N_VGetArrayPointer(p.x1.get()), N_VGetArrayPointer(p.x2.get()), kN));
  }
}

BOOST_AUTO_TEST_CASE(a_zero_pivot_is_a_recoverable_factorisation_failure) {
  Pair p;
  SUNMatZero(p.A2.get());
  for (int i = 0; i < kN; ++i)
    if (i != 3) SM_ELEMENT_D(p.A2.get(), i, i) = 1.0;  // column 3 all zero
  BOOST_TEST(SUNLinSolSetup(p.fast.get(), p.A2.get()) == SUNLS_LUFACT_FAIL);
  BOOST_TEST(SUNLinSolLastFlag(p.fast.get()) == 4);  // as SUNDlsMat_denseGETRF: column + 1
}

BOOST_AUTO_TEST_CASE(matrix_operations_match_sundials_and_survive_a_clone) {
  Pair p;
  sl::use_small_dense_ops(p.A2.get());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  double* a1 = SUNDenseMatrix_Data(p.A1.get());
  double* a2 = SUNDenseMatrix_Data(p.A2.get());
  for (int i = 0; i < kN * kN; ++i) a1[i] = a2[i] = u(rng);
  SUNMatScaleAddI(-0.123, p.A1.get());
  SUNMatScaleAddI(-0.123, p.A2.get());
  BOOST_TEST(same_bits(a1, a2, kN * kN));
  sl::Matrix C{SUNMatClone(p.A2.get())};
  BOOST_REQUIRE(C.get() != nullptr);
  BOOST_TEST(C.get()->ops->scaleaddi == p.A2.get()->ops->scaleaddi);  // the saved Jacobian's too
  BOOST_TEST(SUNMatCopy(p.A2.get(), C.get()) == SUNMAT_SUCCESS);
  BOOST_TEST(same_bits(a2, SUNDenseMatrix_Data(C.get()), kN * kN));
  SUNMatZero(C.get());
  for (int i = 0; i < kN * kN; ++i) BOOST_TEST(SUNDenseMatrix_Data(C.get())[i] == 0.0);
  sl::Matrix W{SUNDenseMatrix(kN + 1, kN + 1, p.ctx.get())};
  BOOST_TEST(SUNMatCopy(p.A2.get(), W.get()) == SUNMAT_ILL_INPUT);
}
