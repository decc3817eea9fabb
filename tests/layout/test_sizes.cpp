// Issue [architecture]: no file over 600 lines and no function over 80 lines in src/ and include/
// (declarative tables marked as such excepted), checked by scripts/check_sizes.py.
#define BOOST_TEST_MODULE sizes
#include <boost/test/unit_test.hpp>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace {
// Runs a command and returns its exit status and what it printed on stdout.
std::pair<int, std::string> run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, out};
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {status, out};
}
}  // namespace

BOOST_AUTO_TEST_CASE(no_file_over_600_lines_and_no_function_over_80) {
  const std::string src = SMAWAVE_SOURCE_DIR;
  const auto [status, out] =
      run("python3 '" + src + "/scripts/check_sizes.py' '" + src + "/src' '" + src + "/include'");
  BOOST_TEST_MESSAGE(out);
  BOOST_TEST(out.find("0 over the limits") != std::string::npos, out);
  BOOST_TEST(status == 0, out);
}

BOOST_AUTO_TEST_CASE(the_checker_finds_a_long_function) {
  // The checker itself: a 90-line function in a scratch file is reported, a marked table is not.
  const std::string dir = std::string(SMAWAVE_BINARY_DIR) + "/sizes_probe";
  std::string body = "int f(int x) {\n";
  for (int i = 0; i < 90; ++i) body += "  x += " + std::to_string(i) + ";\n";
  body += "  return x;\n}\n// a declarative table\nint g(int x) {\n";
  for (int i = 0; i < 90; ++i) body += "  x -= " + std::to_string(i) + ";\n";
  body += "  return x;\n}\n";
  const auto [mk, mko] = run("mkdir -p '" + dir + "'");
  BOOST_REQUIRE(mk == 0);
  FILE* f = std::fopen((dir + "/probe.cpp").c_str(), "w");
  BOOST_REQUIRE(f);
  std::fputs(body.c_str(), f);
  std::fclose(f);
  const auto [status, out] =
      run("python3 '" + std::string(SMAWAVE_SOURCE_DIR) + "/scripts/check_sizes.py' '" + dir + "'");
  BOOST_TEST(status != 0, out);
  BOOST_TEST(out.find("probe.cpp:1: f is 93 lines") != std::string::npos, out);
  BOOST_TEST(out.find("g is 93 lines (a declarative table: exempt)") != std::string::npos, out);
  BOOST_TEST(out.find("1 over the limits") != std::string::npos, out);
}
