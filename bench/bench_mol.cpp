// Benchmark of the MOL rod (issue [mol]): wall time, steps per run and cell updates per second
// against the cell count, for each integrator, on
//   - the elastic rod (E = 100 GPa, rho = 8000, 100 MPa step, 0.3 ms), rtol 1e-6;
//   - the paper's Fig. 10 scene (tension, 500 then 1000 MPa, 0.3 ms), rtol 1e-4.
//   - the case files of issue [mol-speed], loaded as `smawave run` loads them (Case/<case>/<integrator>/<cells>,
//     the integrator by its name in the MOL registry, e.g. Case/0/local/2000):
//     0 cases/verify_elastic.toml (0.45 ms), 1 cases/fig10_three_wave.toml, 2 cases/stiff_transformation.toml,
//     3 the same at Table 2 stiffness (Z1 = 10 MPa), 4 cases/stiff_mol.toml, 5 the same at Table 2 stiffness;
//   - MpmFig10/<cells>: the MPM rod (return map) on cases/fig10_three_wave.toml, for the comparison.
// Integrators: every entry of mol_integrators() (erk, imex, mri, bdf, ssp, split, local), by name:
// Elastic/<integrator>/<cells>, Fig10/<integrator>/<cells> (not the explicit fixed-step ssp).
// Run:  build/release/bench/bench_mol --benchmark_filter='Case/0/local/2000|Case/1/local/2000|MpmFig10'
// Results and targets: docs/perf/mol.md.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "smawave/io/case.hpp"
#include "smawave/material/params.hpp"
#include "smawave/rod/mol.hpp"
#include "smawave/rod/registry.hpp"
#include "smawave/rod/run.hpp"

namespace {

using smawave::History;
using smawave::Scene;

Scene elastic(int cells, const std::string& integ) {
  Scene s;
  s.material.preset = "custom";
  s.material.E_A = s.material.E_M = 100e9;
  s.physics.transformation = s.physics.plasticity = false;
  s.rod.density = 8000.0;
  s.rod.cells = cells;
  s.loading.history = History({0.0}, {100e6}, false);
  s.solver.mol_integrator = smawave::parse_name<smawave::MolIntegrator>(integ);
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
  s.solver.mol_integrator = smawave::parse_name<smawave::MolIntegrator>(integ);
  s.solver.rtol = 1e-4;
  s.output.end_time = 0.3e-3;
  s.output.plots = false;
  return s;
}

void run(benchmark::State& state, const Scene& s) {
  double steps = 0, updates = 0;
  for (auto _ : state) {
    try {
      const smawave::RodResult r = smawave::run_mol(s);
      steps = r.stats.at("steps");
      updates = r.stats.at("cell_updates");
      benchmark::DoNotOptimize(r.xt.stress.data());
    } catch (const std::exception& e) {  // a failed run (e.g. the step budget) is a result
      state.SkipWithError(e.what());
      break;
    }
  }
  state.counters["steps"] = steps;
  state.counters["cell_updates_per_s"] =
      benchmark::Counter(updates, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(smawave::name_of(s.solver.mol_integrator));
}

// The case files as `smawave run` reads them (plots off).
Scene case_scene(int64_t which, int cells, const std::string& integ) {
  static const char* files[] = {"verify_elastic", "fig10_three_wave", "stiff_transformation",
                                "stiff_transformation", "stiff_mol", "stiff_mol"};
  std::vector<std::string> set = {"rod.cells=" + std::to_string(cells), "output.plots=false",
                                  "solver.rod=\"mol\"", "solver.mol_integrator=\"" + integ + "\""};
  if (which == 3) set.push_back("material.Z1_MPa=10.0");
  if (which == 5) { set.push_back("material.Z1_MPa=10.0"); set.push_back("material.Z2_MPa=170.0"); }
  return smawave::io::load_case(std::string(SMAWAVE_SOURCE_DIR "/cases/") + files[which] + ".toml", set).scene;
}

void MpmFig10(benchmark::State& state) {
  const Scene s = smawave::io::load_case(SMAWAVE_SOURCE_DIR "/cases/fig10_three_wave.toml",
                                         {"rod.cells=" + std::to_string(state.range(0)), "output.plots=false"})
                      .scene;
  for (auto _ : state) {
    const smawave::RodResult r = smawave::run_rod(s);
    benchmark::DoNotOptimize(r.xt.stress.data());
  }
  state.SetLabel("mpm/" + smawave::name_of(s.solver.point_integrator));
}

// Registered over the MOL registry: a new integrator is benchmarked by its name.
const int registered = [] {
  using smawave::mol_integrators;
  const auto ms = benchmark::kMillisecond;
  for (const auto& e : mol_integrators())
    for (int cells : {250, 500, 1000, 2000})
      benchmark::RegisterBenchmark(("Elastic/" + std::string(e.name) + "/" + std::to_string(cells)).c_str(),
                                   [n = std::string(e.name), cells](benchmark::State& st) { run(st, elastic(cells, n)); })
          ->Unit(ms)->Iterations(1);
  for (const auto& e : mol_integrators()) {
    if (e.traits.fixed_step && !e.traits.implicit) continue;  // ssp: explicit, no stiff relaxation
    for (int cells : {250, 500, 1000, 2000})
      benchmark::RegisterBenchmark(("Fig10/" + std::string(e.name) + "/" + std::to_string(cells)).c_str(),
                                   [n = std::string(e.name), cells](benchmark::State& st) { run(st, fig10(cells, n)); })
          ->Unit(ms)->Iterations(1);
  }
  for (int which = 0; which < 6; ++which)
    for (const auto& e : mol_integrators())
      for (int cells : {100, 250, 500, 1000, 2000, 4000, 8000})
        benchmark::RegisterBenchmark(
            ("Case/" + std::to_string(which) + "/" + std::string(e.name) + "/" + std::to_string(cells)).c_str(),
            [which, n = std::string(e.name), cells](benchmark::State& st) { run(st, case_scene(which, cells, n)); })
            ->Unit(ms)->Iterations(1);
  return 0;
}();

}  // namespace

BENCHMARK(MpmFig10)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
