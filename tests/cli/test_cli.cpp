#define BOOST_TEST_MODULE cli
// The smawave executable: help, version, exit status 2 with one line for bad input and nothing
// written to --out; manifest.json for a run; the README test command is .ci/run's, verbatim.
#include <boost/test/unit_test.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

struct Result {
  int status = -1;
  std::string out;  // stdout and stderr together
};

Result sh(const std::string& args) {
  Result r;
  const std::string cmd = std::string("cd '") + SMAWAVE_SOURCE_DIR + "' && '" + SMAWAVE_BINARY + "' " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int rc = ::pclose(p);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return r;
}

fs::path tmpdir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("smawave_test_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

BOOST_AUTO_TEST_CASE(help_lists_subcommands) {
  const auto r = sh("--help");
  BOOST_TEST(r.status == 0);
  for (const char* sub : {"point", "run", "validate", "study"}) BOOST_TEST(r.out.find(sub) != std::string::npos);
  BOOST_TEST(r.out.find("return-map") != std::string::npos);  // registry names in the help
}

BOOST_AUTO_TEST_CASE(version) {
  const auto r = sh("--version");
  BOOST_TEST(r.status == 0);
  BOOST_TEST(r.out.find("smawave 0.") == 0u);
}

BOOST_AUTO_TEST_CASE(bad_input_exit_2_one_line_nothing_written) {
  const fs::path out = tmpdir("bad");
  const std::vector<std::string> bad = {
      "run /nonexistent.toml",
      "run cases/verify_elastic.toml --set material.E_A_MPa=-1",
      "run cases/verify_elastic.toml --set rod.lenght_m=1",
      "run cases/verify_elastic.toml --set rod.cells=ten",
      "run cases/verify_elastic.toml --set material.n1=0",
      "run cases/verify_elastic.toml --set loading.times_ms=[0.2,0.1] --set loading.values_MPa=[1,2]",
      "run cases/verify_elastic.toml --set output.profile_times_ms=[9.0]",
      "run cases/verify_elastic.toml --set material.sigma_f0_tr_MPa=100",
      "run cases/verify_elastic.toml --set material.eps_m=0",
      "run cases/verify_elastic.toml --set rod.density_kg_m3=-2",
      "point cases/fig08_backbone.toml --set point.control=torque",
      "run --bogus-option x",
  };
  for (const auto& args : bad) {
    const auto r = sh(args + " --out '" + out.string() + "'");
    BOOST_TEST(r.status == 2, args << " -> " << r.status << ": " << r.out);
    BOOST_TEST(lines(r.out) == 1, args << " printed: " << r.out);
    BOOST_TEST(!fs::exists(out), args << " wrote " << out);
  }
  // no staging directory of this --out left behind either
  const std::string prefix = "." + out.filename().string() + ".staging-";
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    BOOST_TEST(e.path().filename().string().rfind(prefix, 0) == std::string::npos, e.path());
}

BOOST_AUTO_TEST_CASE(exhausted_mol_step_budget_exits_3_with_statistics) {
  const fs::path out = tmpdir("budget");
  const auto r = sh("run cases/stiff_transformation.toml --set rod.cells=100 --set solver.mol_max_steps=10"
                    " --set output.plots=false --out '" + out.string() + "'");
  BOOST_TEST(r.status == 3, r.out);
  BOOST_TEST(r.out.find("ARK_TOO_MUCH_WORK") != std::string::npos, r.out);
  BOOST_TEST(r.out.find("exhausted after 10 steps") != std::string::npos, r.out);
  BOOST_TEST(r.out.find("relax_cells") != std::string::npos, r.out);
  BOOST_TEST(!fs::exists(out));
  // A negative budget is bad input.
  BOOST_TEST(sh("run cases/stiff_transformation.toml --set solver.mol_max_steps=-1 --out '" + out.string() + "'").status == 2);
}

BOOST_AUTO_TEST_CASE(syntax_error_names_file_and_line) {
  const fs::path bad = fs::temp_directory_path() / ("smawave_bad_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(bad) << "[material]\npreset = \"niti-tension\n";
  const auto r = sh("run '" + bad.string() + "'");
  BOOST_TEST(r.status == 2);
  BOOST_TEST(r.out.find(bad.string()) != std::string::npos);
  BOOST_TEST(r.out.find("line 2") != std::string::npos);
  fs::remove(bad);
}

BOOST_AUTO_TEST_CASE(study_subcommand_runs) {
  const fs::path out = tmpdir("study");
  const auto r = sh("study stability cases/verify_elastic.toml --out '" + out.string() + "'");
  BOOST_TEST(r.status == 0, r.out);
  BOOST_TEST(fs::exists(out / "stability.csv"));
  BOOST_TEST(fs::exists(out / "manifest.json"));
  BOOST_TEST(slurp(out / "stability.csv").find("outcome") != std::string::npos);
  fs::remove_all(out);
}

BOOST_AUTO_TEST_CASE(readme_test_command_is_ci) {
  const std::string readme = slurp(fs::path(SMAWAVE_SOURCE_DIR) / "README.md");
  const std::string ci = slurp(fs::path(SMAWAVE_SOURCE_DIR) / ".ci" / "run");
  // The README marks its test command with the line after "<!-- test-command -->".
  const auto mark = readme.find("<!-- test-command -->");
  BOOST_REQUIRE(mark != std::string::npos);
  const auto start = readme.find("\n    ", mark);
  BOOST_REQUIRE(start != std::string::npos);
  std::string cmd = readme.substr(start + 5, readme.find('\n', start + 1) - start - 5);
  BOOST_TEST(!cmd.empty());
  // .ci/run's last non-empty line is the command.
  std::istringstream in(ci);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  BOOST_TEST(last == cmd);
}

BOOST_AUTO_TEST_CASE(run_writes_manifest) {
  const fs::path out = tmpdir("run");
  const auto r = sh("run cases/verify_elastic.toml --set rod.cells=50 --set output.plots=false --out '" +
                    out.string() + "'");
  BOOST_TEST(r.status == 0, r.out);
  BOOST_TEST(fs::exists(out / "manifest.json"));
  const std::string m = slurp(out / "manifest.json");
  for (const char* field : {"\"version\"", "\"git_commit\"", "\"scene\"", "\"dependencies\"", "\"sundials\"",
                            "\"start_time_utc\"", "\"wall_time_s\"", "\"cells\": 50"})
    BOOST_TEST(m.find(field) != std::string::npos, field);
  for (const char* f : {"profiles.csv", "gauges.csv", "summary.json"}) BOOST_TEST(fs::exists(out / f), f);
  fs::remove_all(out);
}
