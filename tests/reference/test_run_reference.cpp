// run_reference on scenes built in code: the paper's Fig. 10, 12 and 13 scenes (tension preset,
// rate-independent backbone), output shapes, the wave table, the reflection record, compression
// by mirror symmetry, and the errors it must raise. Run with --log_level=message to print the
// wave tables quoted in docs/reference.md.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <sstream>

#include "smawave/core/sampling.hpp"
#include "smawave/core/error.hpp"
#include "smawave/material/params.hpp"
#include "smawave/reference/reference.hpp"

using namespace smawave;
namespace tt = boost::test_tools;

namespace {

// fig: 10 (500 MPa for 0.075 ms, then `high`), 12 (150 MPa), 13 (900 MPa).
Scene paper_scene(int fig, const std::string& backbone = "rate_independent", double high = 990e6) {
  Scene sc;
  sc.name = "fig" + std::to_string(fig);
  sc.material = preset("niti-tension");
  // Eq. (22b) as printed (linear in the rate) raises sigma_f to ~42 GPa at 1000 1/s in
  // tension; the reference scenes use the thresholds at their reference values.
  sc.physics.rate_dependence = false;
  sc.solver.backbone = parse_name<Backbone>(backbone);
  sc.solver.reference_segments = 400;
  const double C1 = std::sqrt(sc.material.E_A / sc.rod.density);
  if (fig == 10) {
    sc.loading.history = History({0.0, 0.075e-3}, {500e6, high}, false);
    sc.output.end_time = 0.3e-3;
    sc.output.profile_times = {0.15e-3, 0.3e-3};
  } else if (fig == 12) {
    sc.loading.history = History({0.0}, {150e6}, false);
    sc.output.end_time = 1.5 / C1;
    sc.output.profile_times = {0.5 / C1, 1.5 / C1};
  } else {
    sc.loading.history = History({0.0}, {900e6}, false);
    sc.output.end_time = 1.5 / C1;
    sc.output.profile_times = {0.5 / C1, 1.5 / C1};
  }
  sc.output.gauges = {0.0, 0.5, 0.9};
  return sc;
}

std::string table(const RodResult& r) {
  std::ostringstream os;
  os << "| kind | speed m/s | leading | trailing | ahead MPa | behind MPa | born ms | born m | died ms | died m |\n";
  for (const auto& w : r.exact_waves) {
    os << "| " << w.kind << " | " << w.speed << " | " << w.speed_leading << " | " << w.speed_trailing
       << " | " << w.stress_ahead * 1e-6 << " | " << w.stress_behind * 1e-6 << " | " << w.born_t * 1e3
       << " | " << w.born_x << " | ";
    if (w.died_t) os << *w.died_t * 1e3 << " | " << *w.died_x << " |\n";
    else os << "- | - |\n";
  }
  if (r.exact_reflection.present)
    os << "reflection at " << r.exact_reflection.t * 1e3 << " ms: incident " << r.exact_reflection.incident * 1e-6
       << " MPa, increment " << r.exact_reflection.reflected_increment * 1e-6 << " MPa, eq72b "
       << r.exact_reflection.eq72b * 1e-6 << ", eq74 " << r.exact_reflection.eq74 * 1e-6 << " MPa\n";
  for (const auto& [k, v] : r.stats) os << "  " << k << " = " << v << "\n";
  for (const auto& n : r.notes) os << "note: " << n << "\n";
  return os.str();
}

const Wave* find(const RodResult& r, const std::string& kind) {
  for (const auto& w : r.exact_waves)
    if (w.kind == kind) return &w;
  return nullptr;
}

}  // namespace

BOOST_AUTO_TEST_CASE(fig12_elastic_wave_and_doubling) {
  const Scene sc = paper_scene(12);
  const RodResult r = run_reference(sc);
  BOOST_TEST_MESSAGE("Fig. 12 scene\n" << table(r));
  const double C1 = std::sqrt(sc.material.E_A / sc.rod.density);
  BOOST_TEST(r.solver == "reference");
  BOOST_TEST_REQUIRE(r.exact_waves.size() == 2u);
  BOOST_TEST(r.exact_waves[0].kind == "austenite_elastic");
  BOOST_TEST(r.exact_waves[0].speed == C1, tt::tolerance(1e-12));
  BOOST_TEST(r.exact_waves[1].kind == "reflected_austenite_elastic");
  BOOST_TEST(r.exact_reflection.present);
  BOOST_TEST(r.exact_reflection.incident == 150e6, tt::tolerance(1e-12));
  BOOST_TEST(r.exact_reflection.reflected_increment == r.exact_reflection.eq72b, tt::tolerance(1e-12));
  // Profiles: max(cells, 200) points; 1.5 L/C1: doubled near the wall, incident elsewhere.
  BOOST_TEST_REQUIRE(r.profiles.size() == 2u);
  BOOST_TEST(r.profiles[1].x.size() == static_cast<std::size_t>(sc.rod.cells));
  BOOST_TEST(r.profiles[1].stress.front() == 300e6, tt::tolerance(1e-12));
  BOOST_TEST(r.profiles[1].stress.back() == 150e6, tt::tolerance(1e-12));
  BOOST_TEST(r.profiles[0].stress.front() == 0.0);
  BOOST_TEST(r.profiles[0].velocity.back() == 150e6 / (sc.rod.density * C1), tt::tolerance(1e-12));
  BOOST_TEST(r.profiles[0].strain.back() == 150e6 / sc.material.E_A, tt::tolerance(1e-12));
  // Gauges every end_time / 1000; x-t field 200 columns x 301 rows, on the rod solvers' rule
  // (core/sampling.hpp: every end_time / 300; 201 rows before issue #16 was closed).
  BOOST_TEST_REQUIRE(r.gauges.size() == 3u);
  BOOST_TEST(r.gauges[1].t.size() == 1001u);
  BOOST_TEST(r.gauges[1].t[1] == sc.output.end_time / 1000, tt::tolerance(1e-12));
  BOOST_TEST(r.gauges[0].stress.back() == 300e6, tt::tolerance(1e-12));
  BOOST_TEST(r.xt.x.size() == 200u);
  BOOST_TEST(r.xt.t == smawave::uniform_times(smawave::xt_interval(0.0, sc.output.end_time), sc.output.end_time));
  BOOST_TEST(r.xt.t.size() == 301u);
  BOOST_TEST(r.xt.stress.size() == 200u * 301u);
  BOOST_TEST(r.xt.at(300, 0) == 300e6, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(fig13_three_stage_waves_and_eq74) {
  const Scene sc = paper_scene(13);
  const RodResult r = run_reference(sc);
  BOOST_TEST_MESSAGE("Fig. 13 scene\n" << table(r));
  const Wave* a = find(r, "austenite_elastic");
  BOOST_TEST_REQUIRE(a);
  BOOST_TEST(a->speed == std::sqrt(sc.material.E_A / sc.rod.density), tt::tolerance(1e-12));
  BOOST_TEST(a->stress_behind == 380e6, tt::tolerance(1e-9));
  BOOST_TEST(find(r, "plastic"));
  const Wave* rt = find(r, "reflected_transformation");
  BOOST_TEST_REQUIRE(rt);
  // The incident precursor is at sigma_s: the exact increment is within 3% of eq. (74).
  BOOST_TEST(r.exact_reflection.incident == 380e6, tt::tolerance(1e-9));
  BOOST_TEST(r.exact_reflection.reflected_increment == r.exact_reflection.eq74, tt::tolerance(0.03));
  BOOST_TEST(r.exact_reflection.reflected_increment < 0.5 * r.exact_reflection.eq72b);
}

BOOST_AUTO_TEST_CASE(fig10_step_and_overtaking) {
  const RodResult r = run_reference(paper_scene(10));
  BOOST_TEST_MESSAGE("Fig. 10 scene (990 MPa second step)\n" << table(r));
  BOOST_TEST(find(r, "austenite_elastic"));
  const Wave* t = find(r, "transformation");
  BOOST_TEST_REQUIRE(t);
  BOOST_TEST(t->stress_ahead == 380e6, tt::tolerance(1e-9));
  BOOST_TEST(t->stress_behind == 500e6, tt::tolerance(1e-9));
  const Wave* k = find(r, "composite");
  BOOST_TEST_REQUIRE(k);
  BOOST_TEST(k->born_t == 0.075e-3, tt::tolerance(1e-12));
  BOOST_TEST(k->speed > t->speed_trailing);
  // Before the precursor reaches the wall there is no reflection.
  BOOST_TEST(!r.exact_reflection.present);
  // The stress profile at 0.3 ms is monotone towards the loaded end (monotone loading).
  const auto& p = r.profiles.back();
  for (std::size_t i = 1; i < p.stress.size(); ++i) BOOST_TEST(p.stress[i] >= p.stress[i - 1] - 1e3);
}

BOOST_AUTO_TEST_CASE(compression_is_the_mirror_image) {
  Scene sc = paper_scene(12);
  sc.loading.history = History({0.0}, {-150e6}, false);
  const RodResult r = run_reference(sc);
  BOOST_TEST(r.profiles[1].stress.front() == -300e6, tt::tolerance(1e-12));
  BOOST_TEST(r.profiles[0].velocity.back() < 0.0);
  BOOST_TEST(r.exact_reflection.incident == -150e6, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(velocity_loading) {
  Scene sc = paper_scene(12);
  sc.loading.kind = LoadKind::velocity;
  sc.loading.history = History({0.0}, {5.0}, false);
  const RodResult r = run_reference(sc);
  const double Z = sc.rod.density * std::sqrt(sc.material.E_A / sc.rod.density);
  BOOST_TEST(r.profiles[0].stress.back() == Z * 5.0, tt::tolerance(1e-9));
  BOOST_TEST(r.profiles[0].velocity.back() == 5.0, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(errors) {
  // The rate-independent plastic branch saturates near 991 MPa: 1000 MPa cannot be carried.
  BOOST_REQUIRE_THROW(run_reference(paper_scene(10, "rate_independent", 1000e6)), InputError);
  BOOST_REQUIRE_THROW(run_reference(paper_scene(12, "no-such-backbone")), InputError);
  Scene sc = paper_scene(12);
  sc.loading.history = History({0.0, 1e-5}, {100e6, -100e6}, false);
  BOOST_REQUIRE_THROW(run_reference(sc), InputError);
  sc.loading.history = History();
  BOOST_REQUIRE_THROW(run_reference(sc), InputError);
}

BOOST_AUTO_TEST_CASE(fig10_driven_backbone_carries_1000_MPa) {
  // With the driven backbone (overstress at the nominal rate) 1000 MPa is a monotone-loading
  // state; 100 segments keep the test short (docs/reference.md quotes 400).
  Scene sc = paper_scene(10, "driven", 1000e6);
  sc.solver.reference_segments = 100;
  const RodResult r = run_reference(sc);
  BOOST_TEST_MESSAGE("Fig. 10 scene, driven backbone, 100 segments\n" << table(r));
  BOOST_TEST(r.profiles.back().stress.back() == 1000e6, tt::tolerance(1e-9));
  BOOST_TEST(find(r, "austenite_elastic"));
  BOOST_TEST(find(r, "transformation"));
  const Wave* p = find(r, "plastic");
  BOOST_TEST_REQUIRE(p);
  BOOST_TEST(p->stress_behind == 1000e6, tt::tolerance(1e-9));
  BOOST_TEST(p->born_t == 0.075e-3, tt::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(ramp_history_is_a_fine_staircase) {
  // A ramp 0 -> 150 MPa over 0.1 ms on the elastic stage: the profile at 0.15 ms reproduces the
  // ramp delayed by (L - x)/C1, within one step of the 50-step staircase (3 MPa).
  Scene sc = paper_scene(12);
  sc.loading.history = History({0.1e-3}, {150e6}, true);
  sc.output.end_time = 0.15e-3;
  sc.output.profile_times = {0.15e-3};
  const RodResult r = run_reference(sc);
  const double C1 = std::sqrt(sc.material.E_A / sc.rod.density);
  const auto& p = r.profiles.front();
  double worst = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double tau = 0.15e-3 - (1.0 - p.x[i]) / C1;
    worst = std::max(worst, std::abs(p.stress[i] - sc.loading.history.value(tau)));
  }
  BOOST_TEST(worst <= 3.0e6 + 1.0);
  BOOST_TEST(worst > 0.0);  // a staircase, not the ramp itself
}
