// Registry of point integrators: names -> factories (see include/smawave/point/integrator.hpp).
#include <algorithm>
#include <string>

#include "common.hpp"
#include "smawave/core/error.hpp"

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

const std::vector<std::string>& point_integrator_names() {
  static const std::vector<std::string> names = {"arkode-dirk", "arkode-erk", "cvode-bdf",
                                                 "semi-implicit", "return-map"};
  return names;
}

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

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
