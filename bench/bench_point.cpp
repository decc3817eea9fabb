// Cost of one point update (PointIntegrator::advance) for each integrator in three states of
// the tension preset (rate-independent thresholds): austenite elastic, transforming (strain
// 0.03) and plastic (strain 0.11), dt = 0.1 us, strain rate 1000 1/s, rtol 1e-6.
//   cmake --build build/release --target bench_point && build/release/bench/bench_point
// Results and targets: docs/perf/point.md.
#include <benchmark/benchmark.h>

#include "smawave/point/driver.hpp"

using namespace smawave;

namespace {

const Model1D& model() {
  static const Model1D m(preset("niti-tension"), Physics{true, true, false});
  return m;
}

State1D state_at(double strain) {
  if (strain == 0.0) return State1D{100e6, 0.0, 0.0, 0.0, 0.0, 0.0};
  PointIntegratorOptions o;
  o.rtol = 1e-10;
  auto it = make_point_integrator("arkode-dirk", model(), o);
  State1D y;
  const double rate = 1000.0, dt = 1e-7;
  const int n = static_cast<int>(strain / (rate * dt) + 0.5);
  PointHint h;
  for (int k = 0; k < n; ++k) it->advance(y, rate, dt, &h);
  return y;
}

void bench(benchmark::State& st, std::string name, double strain) {
  PointIntegratorOptions o;
  o.rtol = 1e-6;
  auto it = make_point_integrator(name, model(), o);
  const State1D base = state_at(strain);
  PointHint hint;
  State1D y = base;
  it->advance(y, 1000.0, 1e-7, &hint);  // warm the hint, as in a rod time loop
  it->reset_stats();
  for (auto _ : st) {
    y = base;
    it->advance(y, 1000.0, 1e-7, &hint);
    benchmark::DoNotOptimize(y);
  }
  const auto& s = it->stats();
  const double c = static_cast<double>(std::max(1L, s.calls));
  st.counters["steps"] = static_cast<double>(s.steps) / c;
  st.counters["rhs"] = static_cast<double>(s.rhs_evals) / c;
  st.counters["etf"] = static_cast<double>(s.error_test_fails) / c;
  st.counters["skips"] = static_cast<double>(s.elastic_skips) / c;
}

const int registered = [] {
  for (const auto& name : point_integrator_names())
    for (auto [label, strain] : {std::pair{"elastic", 0.0}, std::pair{"transforming", 0.03},
                                 std::pair{"plastic", 0.11}})
      benchmark::RegisterBenchmark(("point/" + name + "/" + label).c_str(), bench, name, strain);
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
