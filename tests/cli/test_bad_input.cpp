#define BOOST_TEST_MODULE bad_input
// Every class of bad input through the executable (issue [hardening]): the exit code, one line
// on stderr that names the key (with its unit), the value as written and where it came from,
// and nothing written: neither --out nor the parent folders the run would have created.
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include <fstream>
#include <ostream>

#include "cli_util.hpp"

namespace fs = std::filesystem;
namespace bdata = boost::unit_test::data;
using smawave::test::run_smawave;
using smawave::test::source;

namespace {

struct Case {
  const char* name;
  std::vector<std::string> args;  // after the subcommand; "{out}" is replaced by --out's value
  int exit_code;
  std::vector<std::string> needles;  // each must appear in the one stderr line
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

const std::string fig10 = source("cases/fig10_three_wave.toml");
const std::string fig12 = source("cases/fig12_elastic_reflection.toml");
const std::string fig08 = source("cases/fig08_backbone.toml");
const std::string fig15c = source("cases/fig15_compression.toml");

const std::vector<Case> cases = {
    {"profile_points_1", {"run", fig12, "--solver", "reference", "--set", "output.profile_points=1"}, 2,
     {"--set: output.profile_points = 1", "at least 2"}},
    {"butcher_table_unknown",
     {"run", fig10, "--set", "solver.point_integrator=arkode-dirk", "--set", "solver.butcher_table=\"NOPE\""}, 2,
     {"solver.butcher_table = \"NOPE\"", "known: ARKODE_"}},
    {"order_99", {"run", fig10, "--set", "solver.order=99"}, 2, {"solver.order = 99", "2..5"}},
    {"mol_order_99", {"run", fig10, "--set", "solver.mol_order=99"}, 2, {"solver.mol_order = 99", "2..5"}},
    {"cells_1e8", {"run", fig10, "--set", "rod.cells=100000000"}, 2, {"rod.cells = 100000000", "GiB", "limits.memory_GiB"}},
    {"profile_points_1e8", {"run", fig10, "--set", "output.profile_points=100000000"}, 2,
     {"output.profile_points", "limits.memory_GiB"}},
    {"point_samples_1e8", {"point", fig08, "--set", "point.samples=100000000"}, 2, {"point.samples", "limits.memory_GiB"}},
    {"xt_interval_tiny", {"run", fig10, "--set", "output.xt_interval_ms=1e-12"}, 2, {"output.xt_interval_ms", "limits."}},
    {"dt_tiny", {"run", fig10, "--set", "solver.dt_us=1e-9"}, 2, {"solver.dt_us", "time steps", "limits.steps"}},
    {"cfl_tiny", {"run", fig10, "--set", "rod.cfl=1e-300"}, 2, {"rod.cfl", "limits.steps"}},
    {"point_strain_huge", {"point", fig08, "--set", "point.strain_max=100"}, 2, {"point.strain_max", "integrator calls"}},
    {"nan_value", {"run", fig10, "--set", "material.E_A_MPa=nan"}, 2, {"--set: material.E_A_MPa = nan", "finite"}},
    {"negative_modulus", {"run", fig10, "--set", "material.E_A_MPa=-5"}, 2, {"--set: material.E_A_MPa = -5", "positive"}},
    {"stress_control_without_peak", {"point", fig08, "--set", "point.control=stress"}, 2,
     {"point.stress_max_MPa", "nonzero"}},
    {"reference_load_beyond_backbone",
     {"run", fig15c, "--solver", "reference", "--set", "loading.values_MPa=[-30000]"}, 2,
     {"loading.values_MPa = -30000", "backbone"}},
    {"unknown_key", {"run", fig10, "--set", "rod.lenght_m=2"}, 2, {"rod.lenght_m", "did you mean rod.length_m?"}},
    {"unknown_name", {"run", fig10, "--set", "solver.rod=mmp"}, 2, {"solver.rod = mmp", "did you mean \"mpm\"?"}},
    {"long_value_cut",
     {"run", fig10, "--set", "solver.rod=" + std::string(200, 'x')}, 2, {"solver.rod = xxxx", "..."}},
    // output.fields, output.field_interval_ms, output.xt_columns, limits.disk_GiB
    {"fields_unknown", {"run", fig10, "--set", "output.fields=vtk"}, 2, {"output.fields = vtk", "known: none, hdf5"}},
    {"field_interval_negative", {"run", fig10, "--set", "output.fields=hdf5", "--set", "output.field_interval_ms=-1"}, 2,
     {"output.field_interval_ms = -1", "must not be negative"}},
    {"field_interval_without_fields", {"run", fig10, "--set", "output.field_interval_ms=0.01"}, 2,
     {"output.field_interval_ms = 0.01", "only with output.fields"}},
    {"field_interval_past_end", {"run", fig10, "--set", "output.fields=hdf5", "--set", "output.field_interval_ms=1"}, 2,
     {"output.field_interval_ms = 1", "past end_time_ms"}},
    {"fields_reference", {"run", fig10, "--solver", "reference", "--set", "output.fields=hdf5"}, 2,
     {"output.fields = hdf5", "mpm or mol"}},
    {"fields_147_GiB", {"run", fig10, "--solver", "mol", "--set", "output.fields=hdf5", "--set", "rod.cells=40000"}, 2,
     {"output.fields", "GiB of disk", "limits.disk_GiB"}},
    {"xt_columns_1", {"run", fig10, "--set", "output.xt_columns=1"}, 2, {"output.xt_columns = 1", "at least 2"}},
    {"xt_columns_negative", {"run", fig10, "--set", "output.xt_columns=-1"}, 2, {"output.xt_columns = -1", "0..100000000"}},
    // A solver failure while fields.h5 is being written: exit 3, and no fields.h5 anywhere.
    {"fields_then_solver_failure",
     {"run", fig10, "--solver", "mol", "--set", "rod.cells=100", "--set", "output.fields=hdf5", "--set",
      "solver.mol_max_steps=10"}, 3, {"ARK_TOO_MUCH_WORK", "solver.mol_max_steps"}},
    {"case_is_a_folder", {"run", source("cases")}, 2, {"is a folder, not a case file"}},
    {"missing_case", {"run", "/nonexistent/case.toml"}, 2, {"/nonexistent/case.toml", "cannot read"}},
    {"jobs_zero", {"validate", "--jobs", "0"}, 2, {"--jobs"}},
    {"jobs_negative", {"study", "stability", fig10, "--jobs", "-3"}, 2, {"--jobs"}},
    {"semi_implicit_without_end",
     {"point", fig08, "--set", "solver.point_integrator=semi-implicit", "--set", "material.Z1_MPa=1e-4"}, 3,
     {"SUBSTEP_BUDGET", "solver.max_substeps"}},
};

}  // namespace

BOOST_DATA_TEST_CASE(bad_input_exits_with_one_line_and_writes_nothing, bdata::make(cases), c) {
  const fs::path tmp = smawave::test::fresh_dir(std::string("bad_") + c.name);
  const fs::path out = tmp / "new_parent" / "deeper" / "out";  // parents that do not exist yet
  std::vector<std::string> args = c.args;
  args.insert(args.end(), {"--out", out.string(), "--set", "output.plots=false"});
  if (args[0] == "validate" || args[0] == "study") args.erase(args.end() - 2, args.end());
  const auto r = run_smawave(args);
  BOOST_TEST(r.exit_code == c.exit_code, "stderr: " << r.errors);
  BOOST_TEST(smawave::test::count_lines(r.errors) == 1, "stderr: " << r.errors);
  for (const auto& n : c.needles) BOOST_TEST(r.errors.find(n) != std::string::npos, "'" << n << "' in: " << r.errors);
  BOOST_TEST(r.errors.size() < 1200u);
  BOOST_TEST(!fs::exists(out));
  BOOST_TEST(!fs::exists(tmp / "new_parent"), "a failed run left the parent folders it created");
  fs::remove_all(tmp);
}

BOOST_AUTO_TEST_CASE(a_file_value_is_named_with_its_line) {
  const fs::path tmp = smawave::test::fresh_dir("bad_line");
  std::ifstream in(fig10);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("[material]");
  BOOST_REQUIRE(at != std::string::npos);
  text.insert(text.find('\n', at) + 1, "nu_A = 7.5e0\n");
  int line = 1;
  for (std::size_t i = 0; i < text.find("nu_A = 7.5e0"); ++i) line += text[i] == '\n';
  const fs::path file = tmp / "bad.toml";
  std::ofstream(file) << text;
  const auto r = run_smawave({"run", file.string(), "--out", (tmp / "out").string()});
  BOOST_TEST(r.exit_code == 2);
  // file:line, the key, and the value exactly as written (not 7.5 or 7.500000)
  const std::string want = file.string() + ":" + std::to_string(line) + ": material.nu_A = 7.5e0: ";
  BOOST_TEST(r.errors.find(want) != std::string::npos, r.errors);
  fs::remove_all(tmp);
}
