#define BOOST_TEST_MODULE core
#include <boost/test/unit_test.hpp>

#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"

using namespace smawave;

BOOST_AUTO_TEST_CASE(conversions) {
  BOOST_TEST(units::MPa_to_Pa(1.5) == 1.5e6);
  BOOST_TEST(units::Pa_to_MPa(2.5e6) == 2.5, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(units::ms_to_s(0.075) == 7.5e-5, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(units::s_to_ms(3e-4) == 0.3, boost::test_tools::tolerance(1e-14));
}

BOOST_AUTO_TEST_CASE(derived_speeds) {
  // E = 100 GPa, rho = 8000 kg/m^3: C = sqrt(1.25e7) = 3535.53 m/s
  BOOST_TEST(units::bar_speed(100e9, 8000.0) == 3535.5339059327, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(units::impedance(100e9, 8000.0) == 8000.0 * 3535.5339059327, boost::test_tools::tolerance(1e-12));
  // chord from (0, 0) to (0.01, 1e9) on rho = 8000: sqrt(1e11 / 8000)
  BOOST_TEST(units::chord_speed(1e9, 0.01, 8000.0) == std::sqrt(1e11 / 8000.0), boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(error_messages_are_one_line) {
  InputError e("cases/x.toml", "material.E_A_MPa", "-5", "must be positive");
  BOOST_TEST(std::string(e.what()) == "cases/x.toml: material.E_A_MPa = -5: must be positive");
  SolverError s("cvode-bdf", "CVode", -4, "CV_CONV_FAILURE", 1.5e-4);
  BOOST_TEST(std::string(s.what()).find("CV_CONV_FAILURE") != std::string::npos);
  BOOST_TEST(std::string(s.what()).find('\n') == std::string::npos);
}

BOOST_AUTO_TEST_CASE(error_messages_leave_out_empty_parts) {
  BOOST_TEST(std::string(InputError("a.toml", "", "", "cannot read").what()) == "a.toml: cannot read");
  BOOST_TEST(std::string(InputError("a.toml", "output.end_time_ms", "", "missing required key").what()) ==
             "a.toml: output.end_time_ms: missing required key");
}
