#define BOOST_TEST_MODULE fuzz
// A mutation fuzzer over the shipped cases (issue [hardening]). Each run takes a case from
// cases/, mutates it (a key set to an extreme value, a line deleted or doubled, a number in the
// file replaced) and runs it through the executable with a per-run timeout. It must find:
// no signal, no timeout (the [limits] budget stops every run first), exit 0, 2 or 3 only, one
// line on stderr for bad input, no non-finite number in any CSV or JSON written, and nothing
// written (and no staging folder left) when a run fails.
//
//   test_fuzz -- RUNS SEED      (CTest: 40 runs under the unit label, 300 under slow)
#include <boost/test/unit_test.hpp>

#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include "../cli/cli_util.hpp"
#include "smawave/io/case.hpp"

namespace fs = std::filesystem;

namespace {

using smawave::test::slurp;

const std::vector<std::string> extremes = {
    "0",   "-1",   "1e300", "-1e300", "1e-300", "nan",       "inf",  "-inf",     "100000000", "-100000000",
    "2147483648", "\"\"", "\"zzz\"", "true", "[]", "[1e300, -1e300]", "0.5", "3", "[0.0]", "1e8"};

struct Mutation {
  std::string case_file, text, description;
  std::vector<std::string> sets;
  bool point = false;
};

Mutation mutate(std::mt19937& rng, const std::vector<fs::path>& cases, const std::vector<std::string>& keys) {
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  Mutation m;
  m.case_file = cases[pick(cases.size())].string();
  m.text = slurp(m.case_file);
  m.point = m.text.find("[loading]") == std::string::npos;
  std::vector<std::string> lines;
  {
    std::istringstream in(m.text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  const std::size_t kind = pick(5);
  if (kind <= 1) {  // one or two keys set to extreme values
    for (std::size_t n = 0; n <= kind; ++n) {
      const std::string set = keys[pick(keys.size())] + "=" + extremes[pick(extremes.size())];
      m.sets.push_back(set);
      m.description += "--set " + set + " ";
    }
  } else if (kind == 2 || kind == 3) {  // a line deleted or doubled
    const std::size_t i = pick(lines.size());
    m.description = (kind == 2 ? "deleted line: " : "doubled line: ") + lines[i];
    if (kind == 2) lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
    else lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
  } else {  // a number in the file replaced by an extreme one
    static const std::regex number(R"(-?\b\d+(\.\d+)?([eE][-+]?\d+)?\b)");
    std::vector<std::size_t> with_numbers;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (lines[i].find('=') != std::string::npos && std::regex_search(lines[i], number)) with_numbers.push_back(i);
    if (!with_numbers.empty()) {
      const std::size_t i = with_numbers[pick(with_numbers.size())];
      const std::string e = extremes[pick(extremes.size())];
      lines[i] = std::regex_replace(lines[i], number, e, std::regex_constants::format_first_only);
      m.description = "number replaced: " + lines[i];
    }
  }
  m.text.clear();
  for (const auto& l : lines) m.text += l + "\n";
  return m;
}

bool has_non_finite(const std::string& text) {
  static const std::regex bad(R"((^|[,\s:\[])[-+]?(nan|inf)(inity)?([,\s\]]|$))", std::regex::icase);
  return std::regex_search(text, bad);
}

}  // namespace

BOOST_AUTO_TEST_CASE(mutated_cases_fail_cleanly) {
  auto& suite = boost::unit_test::framework::master_test_suite();
  const int runs = suite.argc > 1 ? std::stoi(suite.argv[1]) : 40;
  const unsigned seed = suite.argc > 2 ? static_cast<unsigned>(std::stoul(suite.argv[2])) : 1u;
  std::vector<fs::path> cases;
  for (const auto& e : fs::directory_iterator(smawave::test::source("cases")))
    if (e.path().extension() == ".toml") cases.push_back(e.path());
  std::sort(cases.begin(), cases.end());
  const auto keys = smawave::io::known_keys();
  std::mt19937 rng(seed);
  const fs::path tmp = smawave::test::fresh_dir("fuzz_" + std::to_string(seed));
  std::map<int, int> by_exit;
  double slowest = 0.0;
  for (int k = 0; k < runs; ++k) {
    const Mutation m = mutate(rng, cases, keys);
    const fs::path file = tmp / fs::path(m.case_file).filename();
    std::ofstream(file) << m.text;
    const fs::path out = tmp / "new" / "out";
    // Figures off and a small budget, so that every run is short: the budget is what is tested.
    std::vector<std::string> args{m.point ? "point" : "run", file.string(), "--out", out.string(),
                                  "--set", "output.plots=false", "--set", "limits.cell_steps=3e6",
                                  "--set", "limits.steps=2e5", "--set", "limits.memory_GiB=0.5"};
    for (const auto& s : m.sets) args.insert(args.end(), {"--set", s});
    const auto r = smawave::test::run_smawave(args, 120.0);
    slowest = std::max(slowest, r.wall_s);
    by_exit[r.timed_out ? -2 : r.signal ? -1 : r.exit_code]++;
    BOOST_TEST_INFO("run " << k << ": " << m.case_file << " " << m.description << "\nstderr: " << r.errors);
    BOOST_TEST(!r.timed_out);
    BOOST_TEST(r.signal == 0);
    BOOST_TEST((r.exit_code == 0 || r.exit_code == 2 || r.exit_code == 3));
    if (r.exit_code == 2) BOOST_TEST(smawave::test::count_lines(r.errors) == 1);
    if (r.exit_code != 0) BOOST_TEST(!fs::exists(tmp / "new"));
    BOOST_TEST(smawave::test::leftovers(tmp / "new").empty());
    if (r.exit_code == 0)
      for (const auto& e : fs::recursive_directory_iterator(out)) {
        const auto ext = e.path().extension();
        if (ext == ".csv" || ext == ".json") BOOST_TEST(!has_non_finite(slurp(e.path())), e.path().string());
      }
    fs::remove_all(tmp / "new");
  }
  std::ostringstream summary;
  summary << runs << " runs (seed " << seed << "):";
  for (const auto& [code, n] : by_exit)
    summary << " " << (code == -2 ? "timeout" : code == -1 ? "signal" : "exit " + std::to_string(code)) << ": " << n;
  summary << "; slowest run " << slowest << " s";
  BOOST_TEST_MESSAGE(summary.str());
  fs::remove_all(tmp);
}
