// Cost of the exact reference: one Riemann solve on the NiTi polygon (the primary 900 MPa wave,
// spanning the whole curve, and a small interaction between two nearby states), and front
// tracking of the Fig. 10 scene (rate-independent backbone, 990 MPa second step) at 100 and 400
// segments.
//   cmake --build build/release --target bench_reference && build/release/bench/bench_reference
// Results: docs/perf/reference.md.
#include <benchmark/benchmark.h>

#include "smawave/material/params.hpp"
#include "smawave/reference/front_tracking.hpp"

using namespace smawave;
using namespace smawave::reference;

namespace {

Curve polygon(int segments) {
  const Curve dense = rate_independent_backbone(preset("niti-tension"), Physics{},
                                                {380e6, 552e6, 730e6}, 2.5e9, 0.5, 4000);
  return make_polygon(dense, segments);
}

void riemann_primary(benchmark::State& st) {
  const Curve c = polygon(400);
  for (auto _ : st) {
    auto sol = riemann_exact(c, 6450.0, Side::of({0.0, 0.0}), Side::traction(900e6));
    benchmark::DoNotOptimize(sol);
  }
}
BENCHMARK(riemann_primary);

void riemann_interaction(benchmark::State& st) {
  const Curve c = polygon(400);
  const State l{0.030, 12.0}, r{0.0302, 12.5};
  for (auto _ : st) {
    auto sol = riemann_exact(c, 6450.0, Side::of(l), Side::of(r));
    benchmark::DoNotOptimize(sol);
  }
}
BENCHMARK(riemann_interaction);

void track_fig10(benchmark::State& st) {
  const Curve c = polygon(static_cast<int>(st.range(0)));
  TrackingProblem p;
  p.step_times = {0.0, 0.075e-3};
  p.step_values = {500e6, 990e6};
  p.end_time = 0.3e-3;
  long events = 0;
  for (auto _ : st) {
    auto r = track_fronts(c, p);
    events = r.events;
    benchmark::DoNotOptimize(r);
  }
  st.counters["events"] = static_cast<double>(events);
  st.counters["per_event_s"] = benchmark::Counter(static_cast<double>(events),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(track_fig10)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
