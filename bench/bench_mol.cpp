// Benchmark of the MOL rod (issue [mol]): wall time, steps per run and cell updates per second
// against the cell count, for each integrator, on
//   - the elastic rod (E = 100 GPa, rho = 8000, 100 MPa step, 0.3 ms), rtol 1e-6;
//   - the paper's Fig. 10 scene (tension, 500 then 1000 MPa, 0.3 ms), rtol 1e-4.
// Run:  build/bench/bench_mol --benchmark_filter='Elastic|Fig10' --benchmark_min_time=0.01
// Results and targets: docs/perf/mol.md.
#include <benchmark/benchmark.h>

#include <string>

#include "smawave/material/params.hpp"
#include "smawave/rod/mol.hpp"

namespace {

using smawave::History;
using smawave::Scene;

const char* integrator(int64_t i) {
  static const char* names[] = {"erk", "imex", "mri", "bdf"};
  return names[i];
}

Scene elastic(int cells, const std::string& integ) {
  Scene s;
  s.material.preset = "custom";
  s.material.E_A = s.material.E_M = 100e9;
  s.physics.transformation = s.physics.plasticity = false;
  s.rod.density = 8000.0;
  s.rod.cells = cells;
  s.loading.history = History({0.0}, {100e6}, false);
  s.solver.mol_integrator = integ;
  s.solver.rtol = 1e-6;
  s.output.end_time = 0.3e-3;
  s.output.plots = false;
  return s;
}

Scene fig10(int cells, const std::string& integ) {
  Scene s;
  s.material = smawave::preset("niti-tension");
  s.physics.rate_dependence = false;  // as cases/fig10_three_wave.toml
  s.rod.cells = cells;
  s.loading.history = History({0.0, 0.075e-3}, {500e6, 1000e6}, false);
  s.solver.mol_integrator = integ;
  s.solver.rtol = 1e-4;
  s.output.end_time = 0.3e-3;
  s.output.plots = false;
  return s;
}

void run(benchmark::State& state, const Scene& s) {
  double steps = 0, updates = 0;
  for (auto _ : state) {
    const smawave::RodResult r = smawave::run_mol(s);
    steps = r.stats.at("steps");
    updates = r.stats.at("cell_updates");
    benchmark::DoNotOptimize(r.xt.stress.data());
  }
  state.counters["steps"] = steps;
  state.counters["cell_updates_per_s"] =
      benchmark::Counter(updates, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(s.solver.mol_integrator);
}

void Elastic(benchmark::State& state) {
  run(state, elastic(static_cast<int>(state.range(1)), integrator(state.range(0))));
}
void Fig10(benchmark::State& state) {
  run(state, fig10(static_cast<int>(state.range(1)), integrator(state.range(0))));
}

}  // namespace

BENCHMARK(Elastic)->ArgsProduct({{0, 1, 2, 3}, {250, 500, 1000, 2000}})
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(Fig10)->ArgsProduct({{0, 1, 2, 3}, {250, 500, 1000, 2000}})
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
