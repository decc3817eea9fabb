// The shared text helpers: CSV quoting, edit distance, nearest name; the progress line's switch.
#include <boost/test/unit_test.hpp>

#include "smawave/core/progress.hpp"
#include "smawave/core/text.hpp"

using namespace smawave;

BOOST_AUTO_TEST_CASE(csv_fields_are_quoted_only_when_needed) {
  BOOST_TEST(csv_field("plain") == "plain");
  BOOST_TEST(csv_field("a,b") == "\"a,b\"");
  BOOST_TEST(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  BOOST_TEST(csv_field("two\nlines") == "\"two lines\"");
  BOOST_TEST(csv_field("cr\rhere") == "\"cr here\"");
}

BOOST_AUTO_TEST_CASE(edit_distance_and_nearest_name) {
  BOOST_TEST(edit_distance("kitten", "sitting") == 3u);
  BOOST_TEST(edit_distance("MPM", "mpm") == 0u);  // case-insensitive
  BOOST_TEST(edit_distance("", "abc") == 3u);
  const std::vector<std::string> names{"arkode-dirk", "arkode-erk", "cvode-bdf", "return-map"};
  BOOST_TEST(nearest_name("retrun-map", names) == "return-map");
  BOOST_TEST(nearest_name("something-else", names).empty());
}

BOOST_AUTO_TEST_CASE(progress_is_off_unless_enabled) {
  BOOST_TEST(!progress::enabled());
  progress::report("x", 0.5, 1.0, 10, 1e-6);  // off: prints nothing, must not crash
  progress::enable(true);
  BOOST_TEST(progress::enabled());
  progress::done();
  progress::enable(false);
  BOOST_TEST(!progress::enabled());
}
