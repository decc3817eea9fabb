// Registry of point integrators: the table of names, traits and factories (see include/smawave/point/integrator.hpp).
#include <algorithm>
#include <string>

#include "common.hpp"
#include "smawave/core/error.hpp"
#include "smawave/core/registry.hpp"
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
  continued += o.continued;
  return *this;
}

void PointIntegrator::advance_batch(State1D* const* y, const double* eps_dot, PointHint* const* hint,
                                    std::size_t n, double dt, PointHint*) {
  for (std::size_t i = 0; i < n; ++i) advance(*y[i], eps_dot[i], dt, hint ? hint[i] : nullptr);
}

namespace {
using P = SundialsPackage;
using B = ButcherFamily;
// {id, name, {adaptive, implicit, fixed_step, package, batchable, tables}, make}
constexpr PointIntegratorEntry kIntegrators[] = {
    {PointMethod::arkode_dirk, "arkode-dirk", {true, true, false, P::arkode, true, B::dirk}, detail::make_arkode_dirk},
    {PointMethod::arkode_erk, "arkode-erk", {true, false, false, P::arkode, true, B::erk}, detail::make_arkode_erk},
    {PointMethod::cvode_bdf, "cvode-bdf", {true, true, false, P::cvode, true, B::none}, detail::make_cvode_bdf},
    {PointMethod::semi_implicit, "semi-implicit", {false, true, true, P::none, false, B::none}, detail::make_semi_implicit},
    {PointMethod::return_map, "return-map", {false, true, true, P::none, false, B::none}, detail::make_return_map},
};
}  // namespace

std::span<const PointIntegratorEntry> point_integrators() { return kIntegrators; }

const PointIntegratorEntry& point_integrator_entry(PointMethod id) { return entry_of(point_integrators(), id); }

std::string name_of(PointMethod id) { return name_of(point_integrators(), id); }

const std::vector<std::string>& point_integrator_names() {
  static const std::vector<std::string> names = names_of(point_integrators());
  return names;
}

std::unique_ptr<PointIntegrator> make_point_integrator(PointMethod id, const Model1D& model,
                                                       const PointIntegratorOptions& opts) {
  return point_integrator_entry(id).make(model, opts);
}

std::unique_ptr<PointIntegrator> make_point_integrator(std::string_view name, const Model1D& model,
                                                       const PointIntegratorOptions& opts) {
  if (const auto* e = find_entry(point_integrators(), name)) return e->make(model, opts);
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
namespace {
using B = ButcherFamily;
constexpr ButcherTableEntry kTables[] = {
    {"ARKODE_ARK324L2SA_ERK_4_2_3", B::erk}, {"ARKODE_ARK436L2SA_ERK_6_3_4", B::erk},
    {"ARKODE_ARK437L2SA_ERK_7_3_4", B::erk}, {"ARKODE_ARK548L2SA_ERK_8_4_5", B::erk},
    {"ARKODE_BOGACKI_SHAMPINE_4_2_3", B::erk}, {"ARKODE_CASH_KARP_6_4_5", B::erk},
    {"ARKODE_DORMAND_PRINCE_7_4_5", B::erk}, {"ARKODE_FEHLBERG_13_7_8", B::erk},
    {"ARKODE_FEHLBERG_6_4_5", B::erk}, {"ARKODE_HEUN_EULER_2_1_2", B::erk},
    {"ARKODE_KNOTH_WOLKE_3_3", B::erk}, {"ARKODE_SAYFY_ABURUB_6_3_4", B::erk},
    {"ARKODE_VERNER_8_5_6", B::erk}, {"ARKODE_ZONNEVELD_5_3_4", B::erk},
    {"ARKODE_ARK324L2SA_DIRK_4_2_3", B::dirk}, {"ARKODE_ARK436L2SA_DIRK_6_3_4", B::dirk},
    {"ARKODE_ARK437L2SA_DIRK_7_3_4", B::dirk}, {"ARKODE_ARK548L2SA_DIRK_8_4_5", B::dirk},
    {"ARKODE_BILLINGTON_3_3_2", B::dirk}, {"ARKODE_CASH_5_2_4", B::dirk},
    {"ARKODE_CASH_5_3_4", B::dirk}, {"ARKODE_ESDIRK324L2SA_4_2_3", B::dirk},
    {"ARKODE_ESDIRK325L2SA_5_2_3", B::dirk}, {"ARKODE_ESDIRK32I5L2SA_5_2_3", B::dirk},
    {"ARKODE_ESDIRK436L2SA_6_3_4", B::dirk}, {"ARKODE_ESDIRK437L2SA_7_3_4", B::dirk},
    {"ARKODE_ESDIRK43I6L2SA_6_3_4", B::dirk}, {"ARKODE_ESDIRK547L2SA2_7_4_5", B::dirk},
    {"ARKODE_ESDIRK547L2SA_7_4_5", B::dirk}, {"ARKODE_KVAERNO_4_2_3", B::dirk},
    {"ARKODE_KVAERNO_5_3_4", B::dirk}, {"ARKODE_KVAERNO_7_4_5", B::dirk},
    {"ARKODE_QESDIRK436L2SA_6_3_4", B::dirk}, {"ARKODE_SDIRK_2_1_2", B::dirk},
    {"ARKODE_SDIRK_5_3_4", B::dirk}, {"ARKODE_TRBDF2_3_3_2", B::dirk},
};
std::vector<std::string> table_names(ButcherFamily f) {
  std::vector<std::string> out;
  for (const auto& t : kTables)
    if (t.family == f) out.emplace_back(t.name);
  return out;
}
}  // namespace

std::span<const ButcherTableEntry> arkode_tables() { return kTables; }

const std::vector<std::string>& arkode_table_names(bool implicit) {
  static const std::vector<std::string> erk = table_names(B::erk), dirk = table_names(B::dirk);
  return implicit ? dirk : erk;
}

}  // namespace smawave
