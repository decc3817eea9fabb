// A point path through an installed smawave: load an installed case with an override, drive the
// point, and check a number that could come out wrong (the elastic branch's slope is E_A).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "smawave/core/error.hpp"
#include "smawave/io/case.hpp"
#include "smawave/workflows/run.hpp"

int main() {
  using namespace smawave;
  try {
    if (!std::filesystem::exists(SMAWAVE_PROGRAM)) {
      std::fprintf(stderr, "smawave::smawave is not installed at %s\n", SMAWAVE_PROGRAM);
      return 1;
    }
    const auto lc = io::load_case(std::string(SMAWAVE_DATA_DIR) + "/cases/fig08_backbone.toml",
                                  {"material.E_A_MPa=60000", "point.strain_max=0.004"});
    const workflows::PointOutput p = workflows::point(lc.scene);
    // The first rows are austenite elastic: stress = E_A strain.
    const auto& r = p.rows.at(1);
    const double slope_MPa = r.stress / r.strain * 1e-6;
    std::printf("integrator %s, %zu rows, elastic slope %.6g MPa (E_A_MPa = 60000)\n", p.integrator.c_str(),
                p.rows.size(), slope_MPa);
    if (std::abs(slope_MPa - 60000.0) > 1e-6 * 60000.0) return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
