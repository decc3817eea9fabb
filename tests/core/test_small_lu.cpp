// The small dense LU shared by the point batch and the MOL block solvers (core/small_lu.hpp):
// fixed and run-time sizes solve a pivoting system exactly, and a singular block is refused.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "smawave/core/small_lu.hpp"

using namespace smawave;

namespace {
// A 6 x 6 block whose first pivot is zero (row exchange needed), with x = (1..6) and b = A x.
void system6(double* A, double* b) {
  const double M[36] = {0, 2, 1, 0, 0, 1,  4, 1, 0, 2, 0, 0,  1, 0, 3, 0, 1, 0,
                        0, 1, 0, 5, 0, 2,  2, 0, 1, 0, 6, 0,  0, 0, 0, 1, 0, 7};
  for (int i = 0; i < 36; ++i) A[i] = M[i];
  for (int i = 0; i < 6; ++i) {
    b[i] = 0.0;
    for (int j = 0; j < 6; ++j) b[i] += M[i * 6 + j] * (j + 1);
  }
}
}  // namespace

BOOST_AUTO_TEST_SUITE(small_lu)

BOOST_AUTO_TEST_CASE(fixed_and_runtime_sizes_solve_a_system_that_needs_pivoting) {
  double A[36], b[6], A2[36], b2[6];
  int p[6], p2[6];
  system6(A, b);
  system6(A2, b2);
  BOOST_TEST(linalg::lu_factor<6>(A, p));
  linalg::lu_solve<6>(A, p, b);
  BOOST_TEST(linalg::lu_factor(A2, p2, 6));
  linalg::lu_solve(A2, p2, b2, 6);
  for (int i = 0; i < 6; ++i) {
    BOOST_TEST(std::abs(b[i] - (i + 1)) < 1e-12);
    BOOST_TEST(b2[i] == b[i]);  // the same operations in the same order
  }
  // A 3 x 3 block (a MOL cell with transformation only: sigma, eps_tr, a).
  // b = B (1, 1, 0.5): row 0: 0 + 1 + 1 = 2; row 1: 3 + 0 + 0.5 = 3.5; row 2: 1 + 1 + 0 = 2.
  double B[9] = {0, 1, 2, 3, 0, 1, 1, 1, 0}, x[3] = {2.0, 3.5, 2.0};
  int q[3];
  BOOST_TEST(linalg::lu_factor<3>(B, q));
  linalg::lu_solve<3>(B, q, x);
  BOOST_TEST(std::abs(x[0] - 1.0) < 1e-14);
  BOOST_TEST(std::abs(x[1] - 1.0) < 1e-14);
  BOOST_TEST(std::abs(x[2] - 0.5) < 1e-14);
}

BOOST_AUTO_TEST_CASE(a_singular_or_non_finite_block_is_refused) {
  double S[4] = {1, 2, 2, 4};
  int p[2];
  BOOST_TEST(!linalg::lu_factor<2>(S, p));
  double N[4] = {NAN, 0, 0, 1};
  BOOST_TEST(!linalg::lu_factor(N, p, 2));
}

BOOST_AUTO_TEST_SUITE_END()
