// MPM rod throughput: particle updates per second (particles x steps / thread CPU time of the
// run) against the particle count, for an elastic scene (inlined Hooke law) and for the
// paper's Fig. 10 scene with each point integrator. Results and the command: docs/perf/mpm.md.
//   build/<dir>/bench/bench_mpm --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"
#include "smawave/rod/mpm.hpp"

using namespace smawave;

namespace {

// Elastic rod, E = 100 GPa, rho = 8000 kg/m^3, 2 particles per cell, 1000 steps.
Scene elastic(int particles) {
  Scene s;
  s.material.preset = "custom";
  s.material.E_A = s.material.E_M = 100e9;
  s.physics.transformation = s.physics.plasticity = false;
  s.rod.density = 8000.0;
  s.rod.cells = particles / 2;
  s.rod.particles_per_cell = 2;
  s.loading.history = History({0.0}, {100e6}, false);
  const double C = std::sqrt(100e9 / 8000.0);
  s.output.end_time = 1000 * s.rod.cfl * (1.0 / s.rod.cells) / C;
  s.output.xt_interval = s.output.end_time / 10;
  s.output.plots = false;
  return s;
}

Scene fig10(int cells, const std::string& integrator) {
  return io::load_case((io::source_dir() / "cases" / "fig10_three_wave.toml").string(),
                       {"rod.cells=" + std::to_string(cells), "output.plots=false",
                        "solver.point_integrator=" + integrator})
      .scene;
}

void report(benchmark::State& st, const RodResult& r, double& updates, double& cpu) {
  updates += r.stats.at("particle_updates");
  cpu += r.stats.at("cpu_s");
  st.counters["updates_per_s"] = updates / cpu;
  st.counters["particles"] = r.stats.at("particles");
  st.counters["steps"] = r.stats.at("steps");
  st.counters["run_cpu_s"] = r.stats.at("cpu_s");
}

template <int Shape>
void BM_mpm_elastic(benchmark::State& st) {
  static const char* shapes[] = {"gimp", "linear", "bspline2"};
  Scene s = elastic(static_cast<int>(st.range(0)));
  s.solver.mpm_shape = smawave::parse_name<smawave::MpmShape>(shapes[Shape]);
  st.SetLabel(shapes[Shape]);
  double updates = 0, cpu = 0;
  for (auto _ : st) {
    const RodResult r = run_mpm(s);
    report(st, r, updates, cpu);
  }
}
BENCHMARK_TEMPLATE(BM_mpm_elastic, 0)->Arg(1000)->Arg(4000)->Arg(16000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_mpm_elastic, 1)->Arg(1000)->Arg(4000)->Arg(16000)->Arg(64000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_mpm_elastic, 2)->Arg(1000)->Arg(4000)->Arg(16000)->Arg(64000)->Unit(benchmark::kMillisecond);

template <int I>
void BM_mpm_fig10(benchmark::State& st) {
  static const char* names[] = {"return-map", "semi-implicit", "arkode-erk", "cvode-bdf",
                                "arkode-dirk"};
  const Scene s = fig10(static_cast<int>(st.range(0)), names[I]);
  st.SetLabel(names[I]);
  double updates = 0, cpu = 0;
  for (auto _ : st) {
    const RodResult r = run_mpm(s);
    report(st, r, updates, cpu);
  }
}
// cells (x 2 particles per cell), to 0.3 ms. Targets (issue [mpm]): 2000 cells under 1 s with
// return-map and under 15 s with arkode-dirk.
BENCHMARK_TEMPLATE(BM_mpm_fig10, 0)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_mpm_fig10, 1)->Arg(500)->Arg(2000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_mpm_fig10, 2)->Arg(500)->Arg(2000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_mpm_fig10, 3)->Arg(500)->Arg(2000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_mpm_fig10, 4)->Arg(500)->Arg(2000)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
