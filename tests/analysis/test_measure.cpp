// Measuring in one place (analysis/measure.hpp, metrics.hpp) on synthetic results whose answers
// are known: a measured run gets the wave its field shows, the reference keeps its exact waves,
// compare() matches runs to the key waves and times a run that has no front by the key's level,
// and the study metrics vanish on identical runs and see a known offset.
#define BOOST_TEST_MODULE measure
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>

#include "smawave/analysis/measure.hpp"
#include "smawave/analysis/metrics.hpp"
#include "smawave/material/model.hpp"
#include "tension_scene.hpp"

using namespace smawave;

namespace {

Scene tension_scene() {
  Scene sc = test::tension_scene();
  sc.output.end_time = 6e-4;
  return sc;
}

// A 200 MPa step (austenite elastic) born at the loaded end x = 1 at t = 0, running toward the
// wall at 900 m/s (smeared over 2 cm), sampled on 200 cells and 60 snapshots.
RodResult step_run(const std::string& solver) {
  RodResult r;
  r.solver = solver;
  for (int i = 0; i < 200; ++i) r.xt.x.push_back((i + 0.5) / 200);
  for (int k = 0; k <= 60; ++k) r.xt.t.push_back(6e-4 * k / 60);
  for (double t : r.xt.t)
    for (double x : r.xt.x) r.xt.stress.push_back(200e6 * std::clamp((x - (1.0 - 900.0 * t)) / 0.02 + 0.5, 0.0, 1.0));
  return r;
}

Wave exact_step() {
  Wave w;
  w.kind = "austenite_elastic";
  w.speed = 900.0;
  w.stress_behind = 200e6;
  w.born_x = 1.0;
  return w;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_measured_run_gets_the_wave_of_its_field) {
  const Scene sc = tension_scene();
  const auto m = analysis::measure(step_run("mol"), sc);
  BOOST_TEST(!m.exact);
  BOOST_REQUIRE_EQUAL(m.waves.size(), 1u);
  BOOST_TEST(m.waves[0].kind == "austenite_elastic");
  BOOST_TEST(std::abs(m.waves[0].speed - 900.0) < 5.0, "speed " << m.waves[0].speed);
  BOOST_TEST(m.xcorr.empty());  // not asked for
}

BOOST_AUTO_TEST_CASE(the_reference_keeps_its_exact_waves) {
  const Scene sc = tension_scene();
  RodResult r = step_run("reference");
  r.exact_waves = {exact_step()};
  r.exact_reflection.present = true;
  r.exact_reflection.reflected_increment = 123e6;
  analysis::MeasureOptions what;
  what.xcorr = true;
  const auto m = analysis::measure(r, sc, what);
  BOOST_TEST(m.exact);
  BOOST_REQUIRE_EQUAL(m.waves.size(), 1u);
  BOOST_TEST(m.waves[0].speed == 900.0);  // exact, not re-measured
  BOOST_TEST(m.reflection.reflected_increment == 123e6);
  BOOST_REQUIRE_EQUAL(m.xcorr.size(), 1u);  // one per wave (no gauges here: not ok)
  BOOST_TEST(!m.xcorr[0].ok);
  BOOST_REQUIRE_EQUAL(m.window_speed.size(), 1u);
  BOOST_TEST(m.window_speed[0] == 900.0);
}

BOOST_AUTO_TEST_CASE(compare_matches_runs_and_times_a_missing_front_by_its_level) {
  const Scene sc = tension_scene();
  RodResult ref = step_run("reference"), mpm = step_run("mpm");
  ref.exact_waves = {exact_step()};
  const auto mr = analysis::measure(ref, sc), mm = analysis::measure(mpm, sc);
  RodResult flat = step_run("mol");
  analysis::Measurements none;  // a run whose tracker found no front
  std::vector<analysis::RunView> runs = {{"reference", &ref, &mr}, {"mpm", &mpm, &mm}};
  auto c = analysis::compare(runs, "reference", 0.03);
  BOOST_REQUIRE_EQUAL(c.keys.size(), 1u);
  BOOST_TEST(c.match.at("mpm")[0] == 0);
  BOOST_TEST(!c.level_all[0]);
  BOOST_TEST(!c.level_speed.at("mpm")[0].has_value());  // matched: not timed by level
  runs.push_back({"mol", &flat, &none});
  c = analysis::compare(runs, "reference", 0.03);
  BOOST_TEST(c.match.at("mol")[0] == -1);
  BOOST_TEST(c.level_all[0]);
  for (const char* s : {"mpm", "mol"}) {
    const auto v = c.level_speed.at(s)[0];
    BOOST_REQUIRE_MESSAGE(v.has_value(), s);
    BOOST_TEST(std::abs(*v - 900.0) < 9.0, s << " level speed " << *v);
  }
  BOOST_TEST(!c.level_speed.at("reference")[0].has_value());  // the key keeps its own speed
}

BOOST_AUTO_TEST_CASE(study_metrics_vanish_on_identical_runs_and_see_an_offset) {
  const std::vector<double> ref = {1.0, 2.0, 3.0, 4.0};
  BOOST_TEST(analysis::path_error(ref, 1e-7, ref, 1e-7) == 0.0);
  const std::vector<double> off = {1.0, 2.0, 3.4, 4.0};
  BOOST_TEST(analysis::path_error(off, 1e-7, ref, 1e-7) == 0.1, boost::test_tools::tolerance(1e-12));
  // A step 1.5 times the reference's: its value at 1.5e-7 s is interpolated (1.5), 3.5 against 3
  // at 3e-7 s is the largest difference, 0.5 of the peak 4.
  BOOST_TEST(analysis::path_error({1.5, 3.5}, 1.5e-7, ref, 1e-7) == 0.125,
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(std::isnan(analysis::path_error(ref, 1e-7, {}, 1e-7)));
  const Scene sc = tension_scene();
  RodResult a = step_run("mol");
  Profile p;
  p.x = {0.0, 0.5, 1.0};
  p.stress = {0.0, 100e6, 200e6};
  a.profiles = {p};
  GaugeSeries g;
  g.x = 0.5;
  for (int k = 0; k <= 100; ++k) {
    g.t.push_back(6e-6 * k);
    g.stress.push_back(k < 50 ? 0.0 : 200e6);
  }
  a.gauges = {g};
  const auto same = analysis::rod_error(a, a, sc);
  BOOST_TEST(same.arrival == 0.0);
  BOOST_TEST(same.profile == 0.0);
  RodResult b = a;
  b.profiles[0].stress[1] = 150e6;  // 50 MPa off at the middle: L1 = 0.5 * 50 MPa * 1 m
  const auto e = analysis::rod_error(b, a, sc);
  BOOST_TEST(e.profile == 0.125, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(e.total() == 0.125, boost::test_tools::tolerance(1e-12));
}
