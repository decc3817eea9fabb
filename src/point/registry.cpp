// Registry of point integrators: names -> factories (see include/smawave/point/integrator.hpp).
#include <algorithm>
#include <string>

#include "common.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/text.hpp"

namespace smawave {

PointStats& PointStats::operator+=(const PointStats& o) noexcept {
  calls += o.calls;
  elastic_skips += o.elastic_skips;
  steps += o.steps;
  rhs_evals += o.rhs_evals;
  jac_evals += o.jac_evals;
  nonlin_iters += o.nonlin_iters;
  lin_setups += o.lin_setups;
  error_test_fails += o.error_test_fails;
  conv_fails += o.conv_fails;
  not_converged += o.not_converged;
  return *this;
}

void PointIntegrator::advance_batch(State1D* const* y, const double* eps_dot, PointHint* const* hint,
                                    std::size_t n, double dt, PointHint*) {
  for (std::size_t i = 0; i < n; ++i) advance(*y[i], eps_dot[i], dt, hint ? hint[i] : nullptr);
}

const std::vector<std::string>& point_integrator_names() {
  static const std::vector<std::string> names = {"arkode-dirk", "arkode-erk", "cvode-bdf",
                                                 "semi-implicit", "return-map"};
  return names;
}


std::unique_ptr<PointIntegrator> make_point_integrator(std::string_view name, const Model1D& model,
                                                       const PointIntegratorOptions& opts) {
  if (name == "arkode-dirk") return detail::make_arkode_dirk(model, opts);
  if (name == "arkode-erk") return detail::make_arkode_erk(model, opts);
  if (name == "cvode-bdf") return detail::make_cvode_bdf(model, opts);
  if (name == "semi-implicit") return detail::make_semi_implicit(model, opts);
  if (name == "return-map") return detail::make_return_map(model, opts);
  const auto& names = point_integrator_names();
  const auto best = std::min_element(names.begin(), names.end(), [&](const auto& a, const auto& b) {
    return edit_distance(name, a) < edit_distance(name, b);
  });
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InputError("", "solver.point_integrator", std::string(name),
                   "unknown point integrator; did you mean '" + *best + "'? (known: " + known + ")");
}

}  // namespace smawave

namespace smawave {

// The table names of SUNDIALS 6.4 (arkode_butcher_erk.h, arkode_butcher_dirk.h), for the
// load-time check of solver.butcher_table.
const std::vector<std::string>& arkode_table_names(bool implicit) {
  static const std::vector<std::string> erk{
      "ARKODE_ARK324L2SA_ERK_4_2_3", "ARKODE_ARK436L2SA_ERK_6_3_4", "ARKODE_ARK437L2SA_ERK_7_3_4",
      "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_CASH_KARP_6_4_5",
      "ARKODE_DORMAND_PRINCE_7_4_5", "ARKODE_FEHLBERG_13_7_8", "ARKODE_FEHLBERG_6_4_5",
      "ARKODE_HEUN_EULER_2_1_2", "ARKODE_KNOTH_WOLKE_3_3", "ARKODE_SAYFY_ABURUB_6_3_4",
      "ARKODE_VERNER_8_5_6", "ARKODE_ZONNEVELD_5_3_4"};
  static const std::vector<std::string> dirk{
      "ARKODE_ARK324L2SA_DIRK_4_2_3", "ARKODE_ARK436L2SA_DIRK_6_3_4",
      "ARKODE_ARK437L2SA_DIRK_7_3_4", "ARKODE_ARK548L2SA_DIRK_8_4_5", "ARKODE_BILLINGTON_3_3_2",
      "ARKODE_CASH_5_2_4", "ARKODE_CASH_5_3_4", "ARKODE_ESDIRK324L2SA_4_2_3",
      "ARKODE_ESDIRK325L2SA_5_2_3", "ARKODE_ESDIRK32I5L2SA_5_2_3", "ARKODE_ESDIRK436L2SA_6_3_4",
      "ARKODE_ESDIRK437L2SA_7_3_4", "ARKODE_ESDIRK43I6L2SA_6_3_4", "ARKODE_ESDIRK547L2SA2_7_4_5",
      "ARKODE_ESDIRK547L2SA_7_4_5", "ARKODE_KVAERNO_4_2_3", "ARKODE_KVAERNO_5_3_4",
      "ARKODE_KVAERNO_7_4_5", "ARKODE_QESDIRK436L2SA_6_3_4", "ARKODE_SDIRK_2_1_2",
      "ARKODE_SDIRK_5_3_4", "ARKODE_TRBDF2_3_3_2"};
  return implicit ? dirk : erk;
}

}  // namespace smawave
