// Cost of one point update (PointIntegrator::advance) for each integrator in three states of
// the tension preset (rate-independent thresholds): austenite elastic, transforming (strain
// 0.03) and plastic (strain 0.11), dt = 0.1 us, strain rate 1000 1/s, rtol 1e-6.
//   cmake --build build/release --target bench_point && build/release/bench/bench_point
// Results and targets: docs/perf/point.md.
#include <benchmark/benchmark.h>

#include <algorithm>

#include <cstdlib>
#include <vector>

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

// Counters per advance() call (per point in a batch).
void per_call_counters(benchmark::State& st, const PointStats& s) {
  const double c = static_cast<double>(std::max(1L, s.calls));
  st.counters["steps"] = static_cast<double>(s.steps) / c;
  st.counters["rhs"] = static_cast<double>(s.rhs_evals) / c;
  st.counters["etf"] = static_cast<double>(s.error_test_fails) / c;
  st.counters["skips"] = static_cast<double>(s.elastic_skips) / c;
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
  per_call_counters(st, it->stats());
}

// A batch of n points in one advance_batch() call (the MPM rod's use): half transforming, half
// plastic, each with a slightly different strain rate; time per point = time / n.
// calls: consecutive calls per iteration from the base states (1: every call from the base, as
// the first call of a run; 10: a batch that stays together for 10 rod steps, where CVODE goes on
// from its last call); time per point update = time / (n calls).
void bench_batch(benchmark::State& st, std::string name, bool batch, int n, int calls) {
  PointIntegratorOptions o;
  o.rtol = 1e-6;
  o.batch = batch;
  if (const char* t = std::getenv("SMAWAVE_BENCH_TABLE"); t && name == "arkode-dirk") {
    // The loader's check (the bench builds its integrators without it).
    const auto& names = arkode_table_names(true);
    if (std::find(names.begin(), names.end(), t) == names.end()) {
      st.SkipWithError((std::string("SMAWAVE_BENCH_TABLE: not a DIRK table: ") + t).c_str());
      return;
    }
    o.butcher_table = t;
  }
  auto it = make_point_integrator(name, model(), o);
  const State1D tr = state_at(0.03), pl = state_at(0.11);
  std::vector<State1D> base(static_cast<std::size_t>(n)), y;
  std::vector<double> rate(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    base[static_cast<std::size_t>(i)] = i % 2 ? pl : tr;
    rate[static_cast<std::size_t>(i)] = 1000.0 * (1.0 + 0.2 * i / n);
  }
  std::vector<PointHint> hints(static_cast<std::size_t>(n));
  std::vector<PointHint*> hp;
  // Two sets of points, taken in turn: an iteration's first call meets points the integrator has
  // not seen in its last call (a batched solve keeps a point's Jacobian from its previous call).
  std::vector<State1D> y2;
  std::vector<State1D*> yp, yp2;
  y = base;
  y2 = base;
  for (int i = 0; i < n; ++i) {
    yp.push_back(&y[static_cast<std::size_t>(i)]);
    yp2.push_back(&y2[static_cast<std::size_t>(i)]);
    hp.push_back(&hints[static_cast<std::size_t>(i)]);
  }
  PointHint bh;
  it->advance_batch(yp.data(), rate.data(), hp.data(), yp.size(), 1e-7, &bh);  // warm the hints
  it->reset_stats();
  bool second = true;
  for (auto _ : st) {
    auto& ys = second ? y2 : y;
    auto& ps = second ? yp2 : yp;
    second = !second;
    ys = base;
    for (int k = 0; k < calls; ++k) it->advance_batch(ps.data(), rate.data(), hp.data(), ps.size(), 1e-7, &bh);
    benchmark::DoNotOptimize(ys.data());
  }
  st.SetItemsProcessed(st.iterations() * n * calls);
  const auto& s = it->stats();
  const double c = static_cast<double>(std::max(1L, s.calls));
  per_call_counters(st, s);
  st.counters["jac"] = static_cast<double>(s.jac_evals) / c;
  st.counters["nni"] = static_cast<double>(s.nonlin_iters) / c;
  st.counters["ncf"] = static_cast<double>(s.conv_fails) / c;
  st.counters["continued"] = static_cast<double>(s.continued) / std::max(1.0, static_cast<double>(st.iterations()));
  st.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(n * calls), benchmark::Counter::kIsIterationInvariantRate |
                                                             benchmark::Counter::kInvert);
}

// SMAWAVE_BENCH_ITERATIONS=<n>: a fixed iteration count (instruction counts under callgrind:
// docs/perf/point.md).
void fixed_iterations(benchmark::internal::Benchmark* b) {
  if (const char* it = std::getenv("SMAWAVE_BENCH_ITERATIONS"); it && std::atoi(it) > 0) b->Iterations(std::atoi(it));
}

const int registered = [] {
  for (const auto& e : point_integrators())
    for (int n : {1, 64, 1024})
      for (bool batch : {false, true}) {
        if (batch && !e.traits.batchable) continue;
        const std::string name(e.name);
        fixed_iterations(benchmark::RegisterBenchmark(
            ("batch/" + name + (batch ? "/batched/" : "/per-point/") + std::to_string(n)).c_str(),
            bench_batch, name, batch, n, 1));
      }
  // batch_seq/<integrator>/<batched|per-point>/1024: 10 consecutive calls (a stable batch).
  for (const auto& e : point_integrators())
    for (bool batch : {false, true}) {
      if (batch && !e.traits.batchable) continue;
      const std::string name(e.name);
      fixed_iterations(
          benchmark::RegisterBenchmark(("batch_seq/" + name + (batch ? "/batched/" : "/per-point/") + "1024").c_str(),
                                       bench_batch, name, batch, 1024, 10));
    }
  return 0;
}();

const int registered_single = [] {
  for (const auto& name : point_integrator_names())
    for (auto [label, strain] : {std::pair{"elastic", 0.0}, std::pair{"transforming", 0.03},
                                 std::pair{"plastic", 0.11}})
      benchmark::RegisterBenchmark(("point/" + name + "/" + label).c_str(), bench, name, strain);
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
