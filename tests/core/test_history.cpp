#include <boost/test/unit_test.hpp>

#include "smawave/core/history.hpp"

using smawave::History;

BOOST_AUTO_TEST_CASE(piecewise_constant) {
  History h({0.0, 0.075e-3}, {500e6, 1000e6}, false);
  BOOST_TEST(h.value(0.0) == 500e6);
  BOOST_TEST(h.value(0.07e-3) == 500e6);
  BOOST_TEST(h.value(0.075e-3) == 1000e6);
  BOOST_TEST(h.value(1.0) == 1000e6);
  BOOST_TEST(h.max_abs() == 1000e6);
}

BOOST_AUTO_TEST_CASE(piecewise_linear) {
  History h({1e-6, 2e-6}, {100.0, 300.0}, true);
  BOOST_TEST(h.value(0.0) == 0.0);
  BOOST_TEST(h.value(0.5e-6) == 50.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(h.value(1.5e-6) == 200.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(h.value(5e-6) == 300.0);
}
