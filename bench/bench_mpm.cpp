// MPM rod throughput: particle updates per second (particles x steps / thread CPU time of the
// run) against the particle count, for an elastic scene (inlined Hooke law) and for the
// paper's Fig. 10 scene with each point integrator. Results and the command: docs/perf/mpm.md.
//   build/<dir>/bench/bench_mpm --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"
#include "smawave/rod/mpm.hpp"
#include "smawave/rod/registry.hpp"
// The MPM step's threads (internal to src/rod/mpm): their barrier's latency, below.
#include "../src/rod/mpm/team.hpp"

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

// updates_per_s: particles x steps per CPU second of all the run's threads; updates_per_wall_s: per
// wall second; active_updates_per_s: the updates made (the particles at rest skipped) per CPU second.
void report(benchmark::State& st, const RodResult& r, double& updates, double& active, double& cpu, double& wall) {
  updates += r.stats.at("particle_updates");
  cpu += r.stats.at("cpu_s");
  wall += r.stats.at("wall_s");
  active += r.stats.at("particle_updates_active");
  st.counters["updates_per_s"] = updates / cpu;
  st.counters["active_updates_per_s"] = active / cpu;
  st.counters["updates_per_wall_s"] = updates / wall;
  st.counters["run_wall_s"] = r.stats.at("wall_s");
  st.counters["particles"] = r.stats.at("particles");
  st.counters["steps"] = r.stats.at("steps");
  st.counters["run_cpu_s"] = r.stats.at("cpu_s");
}

void BM_mpm_elastic(benchmark::State& st, MpmShape shape, int particles, int threads) {
  Scene s = elastic(particles);
  s.solver.mpm_shape = shape;
  s.solver.threads = threads;
  // The kernel's throughput: every particle in every step (this scene's 1000 steps reach only the
  // last 1000 particles: skipping the rest would measure the skip, docs/mpm.md "Particles at rest").
  s.solver.mpm_skip_rest = false;
  st.SetLabel(name_of(shape));
  double updates = 0, active = 0, cpu = 0, wall = 0;
  for (auto _ : st) {
    const RodResult r = run_mpm(s);
    report(st, r, updates, active, cpu, wall);
  }
}

void BM_mpm_fig10(benchmark::State& st, const std::string& integrator, int cells, int threads) {
  Scene s = fig10(cells, integrator);
  s.solver.threads = threads;
  st.SetLabel(integrator);
  double updates = 0, active = 0, cpu = 0, wall = 0;
  for (auto _ : st) {
    const RodResult r = run_mpm(s);
    report(st, r, updates, active, cpu, wall);
  }
}

// The two-thread barrier of the MPM step (src/rod/mpm/team.hpp), per barrier: a step has 12-16 of
// them. This machine's two cores meet in 0.07 us at some hours and 0.4-0.5 us at others (the
// two-thread MPM runs vary with it by 20 %): run it beside the MPM benchmarks to tell which.
void BM_team_barrier(benchmark::State& st) {
  mpm::Team team;
  team.set_threads(2);
  constexpr int kRounds = 100000;
  double wall = 0.0, rounds = 0.0;
  for (auto _ : st) {
    const double w0 = wall_seconds();
    team.run(2, [&](int t, int T) {
      for (int i = 0; i < kRounds; ++i) team.sync(t, T);
    });
    wall += wall_seconds() - w0;
    rounds += kRounds;
  }
  st.counters["us_per_barrier"] = 1e6 * wall / rounds;
}
BENCHMARK(BM_team_barrier)->Unit(benchmark::kMillisecond)->UseRealTime();

// Registered over the registries, by name: BM_mpm_elastic/<shape>/<particles> for every MPM shape
// (gimp, the default, first), BM_mpm_fig10/<point integrator>/<cells> for every point integrator:
// cells (x 2 particles per cell), to 0.3 ms. Targets (issue [mpm]): 2000 cells under 1 s with
// return-map and under 15 s with arkode-dirk. .../threads:2: the same with solver.threads = 2
// (wall time: updates_per_wall_s, run_wall_s), for the elastic GIMP rod and Fig. 10 at 2000 cells.
const int registered = [] {
  std::vector<MpmShape> shapes = {MpmShape::gimp};
  for (const auto& e : mpm_shapes())
    if (e.id != MpmShape::gimp) shapes.push_back(e.id);
  for (MpmShape shape : shapes)
    for (int n : {1000, 4000, 16000, 64000})
      for (int th : {1, 2}) {
        if (th > 1 && shape != MpmShape::gimp) continue;
        benchmark::RegisterBenchmark(("BM_mpm_elastic/" + name_of(shape) + "/" + std::to_string(n) +
                                      (th > 1 ? "/threads:" + std::to_string(th) : std::string{}))
                                         .c_str(),
                                     BM_mpm_elastic, shape, n, th)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
  for (const auto& e : point_integrators()) {
    const std::string name(e.name);
    const std::vector<int> cells =
        e.id == PointMethod::return_map ? std::vector<int>{250, 500, 1000, 2000} : std::vector<int>{500, 2000};
    for (int c : cells)
      for (int th : {1, 2}) {
        if (th > 1 && c != 2000) continue;
        benchmark::RegisterBenchmark(("BM_mpm_fig10/" + name + "/" + std::to_string(c) +
                                      (th > 1 ? "/threads:" + std::to_string(th) : std::string{}))
                                         .c_str(),
                                     BM_mpm_fig10, name, c, th)
            ->Unit(benchmark::kSecond)
            ->Iterations(1)
            ->UseRealTime();
      }
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
