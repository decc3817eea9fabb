// The globalised stage solver of arkode-dirk and cvode-bdf: see stage_nls.hpp.
#include "stage_nls.hpp"

#include <algorithm>

#include <nvector/nvector_serial.h>

namespace smawave::detail {

namespace {
constexpr int kAll[State1D::size] = {0, 1, 2, 3, 4, 5};
}

StageNls::StageNls(SUNContext ctx, StageOwner owner, const Model1D& m, const PointIntegratorOptions& o,
                   const double& eps_dot)
    : owner_(owner), stage_(m, o), eps_dot_(eps_dot), iters_(std::max(o.max_iters, 3)), nls_(ctx, *this) {}

int StageNls::solve(N_Vector, N_Vector zcor, N_Vector w, double tol, void* mem) {
  StageSystem st;
  if (!stage_system(owner_, mem, st)) return SUN_NLS_MEM_NULL;
  double a[State1D::size];
  for (int i = 0; i < State1D::size; ++i) a[i] = st.pred[i] + st.ssign * st.s[i];
  const long it0 = stage_.iters;
  State1D z;
  const bool ok = stage_.solve(State1D::unpack(a), eps_dot_, st.gamma, State1D::size, kAll, N_VGetArrayPointer(w),
                               tol, iters_, z);
  last_iters = stage_.iters - it0;
  last_fails = ok ? 0 : 1;
  if (!ok) return SUN_NLS_CONV_RECVR;
  const auto zv = z.pack();
  double* c = N_VGetArrayPointer(zcor);
  for (int i = 0; i < State1D::size; ++i) c[i] = zv[static_cast<std::size_t>(i)] - st.pred[i];
  return SUN_NLS_SUCCESS;
}

}  // namespace smawave::detail
