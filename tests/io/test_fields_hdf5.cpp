#define BOOST_TEST_MODULE fields_hdf5
// io::Hdf5FieldWriter on its own: a snapshot series written and read back with the HDF5 C API
// (values, units, the int8 stage, the XDMF file), and its failures: a file it cannot create,
// a file that exists, a non-finite value.
#include <boost/test/unit_test.hpp>

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "smawave/core/error.hpp"
#include "smawave/io/fields_hdf5.hpp"

using namespace smawave;
namespace fs = std::filesystem;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("smawave_h5_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

FieldLayout layout(std::size_t n, bool moving) {
  FieldLayout l;
  l.solver = "mol";
  l.location = moving ? "particle" : "cell";
  l.points = n;
  l.moving = moving;
  l.snapshots = 3;
  l.fields = rod_field_infos();
  return l;
}

// Snapshot k: field f at point i is (f + 1) * 1e6 * (k + 1) + i (stage: (k + i) % 5).
void write_snapshot(io::Hdf5FieldWriter& w, std::size_t k, std::size_t n) {
  std::vector<std::vector<double>> v(8, std::vector<double>(n));
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 0.1 * static_cast<double>(i) + 0.01 * static_cast<double>(k);
    for (std::size_t f = 0; f < 7; ++f) v[f][i] = (f + 1.0) * 1e6 * (k + 1.0) + static_cast<double>(i);
    v[7][i] = static_cast<double>((k + i) % 5);
  }
  std::vector<std::span<const double>> spans(v.begin(), v.end());
  w.write(1e-5 * static_cast<double>(k), x, spans);
}

std::vector<double> read_doubles(hid_t file, const char* name) {
  const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
  BOOST_REQUIRE(ds >= 0);
  const hid_t sp = H5Dget_space(ds);
  std::vector<double> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
  BOOST_REQUIRE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0);
  H5Sclose(sp);
  H5Dclose(ds);
  return out;
}

std::string units(hid_t file, const char* name) {
  const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
  const hid_t a = H5Aopen(ds, "units", H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  char* s = nullptr;
  BOOST_REQUIRE(H5Aread(a, t, &s) >= 0);
  std::string out = s;
  H5free_memory(s);
  H5Tclose(t);
  H5Aclose(a);
  H5Dclose(ds);
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_series_reads_back_with_its_units_and_xdmf) {
  const fs::path d = fresh("series");
  const std::size_t n = 5;
  {
    io::Hdf5FieldWriter w(d / "fields.h5", d / "fields.xmf", "[rod]\ncells = 5\n");
    w.begin(layout(n, true));
    for (std::size_t k = 0; k < 3; ++k) write_snapshot(w, k, n);
    w.end();
    BOOST_TEST(w.snapshots() == 3u);
  }
  const hid_t f = H5Fopen((d / "fields.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  BOOST_REQUIRE(f >= 0);
  const auto t = read_doubles(f, "time");
  BOOST_REQUIRE(t.size() == 3u);
  for (std::size_t k = 0; k < 3; ++k) BOOST_TEST(t[k] == 0.01 * k, boost::test_tools::tolerance(1e-12));  // ms
  const auto stress = read_doubles(f, "stress"), R = read_doubles(f, "R"), strain = read_doubles(f, "strain");
  const auto stage = read_doubles(f, "stage"), x = read_doubles(f, "x");
  BOOST_REQUIRE(stress.size() == 3 * n && x.size() == 3 * n);
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = k * n + i;
      BOOST_TEST(stress[j] == 1.0 * (k + 1.0) + 1e-6 * i, boost::test_tools::tolerance(1e-12));  // Pa -> MPa
      BOOST_TEST(R[j] == 7.0 * (k + 1.0) + 1e-6 * i, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(strain[j] == 3e6 * (k + 1.0) + i);  // dimensionless: as given
      BOOST_TEST(stage[j] == static_cast<double>((k + i) % 5));
      BOOST_TEST(x[j] == 0.1 * i + 0.01 * k);
    }
  BOOST_TEST(units(f, "stress") == "MPa");
  BOOST_TEST(units(f, "velocity") == "m/s");
  BOOST_TEST(units(f, "time") == "ms");
  const hid_t st = H5Dopen2(f, "stage", H5P_DEFAULT);
  const hid_t ty = H5Dget_type(st);
  BOOST_TEST(H5Tget_size(ty) == 1u);
  H5Tclose(ty);
  H5Dclose(st);
  H5Fclose(f);
  std::ifstream xmf(d / "fields.xmf");
  std::stringstream text;
  text << xmf.rdbuf();
  const std::string s = text.str();
  std::size_t grids = 0;
  for (std::size_t p = s.find("<Grid Name=\"t"); p != std::string::npos; p = s.find("<Grid Name=\"t", p + 1)) ++grids;
  BOOST_TEST(grids == 3u);
  BOOST_TEST(s.find("fields.h5:/stress") != std::string::npos);
  BOOST_TEST(s.find("<Time Value=\"0.02") != std::string::npos);
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(a_file_it_cannot_create_is_an_input_error_with_hdf5s_diagnosis) {
  io::Hdf5FieldWriter w("/nonexistent/folder/fields.h5", "/nonexistent/folder/fields.xmf", "");
  try {
    w.begin(layout(4, false));
    BOOST_FAIL("begin() did not throw");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("H5Fcreate failed") != std::string::npos, e.what());
    BOOST_TEST(e.value() == "/nonexistent/folder/fields.h5");
  }
}

BOOST_AUTO_TEST_CASE(an_existing_file_is_not_overwritten) {
  const fs::path d = fresh("exists");
  std::ofstream(d / "fields.h5") << "not ours";
  io::Hdf5FieldWriter w(d / "fields.h5", d / "fields.xmf", "");
  BOOST_CHECK_THROW(w.begin(layout(4, false)), InputError);
  std::ifstream in(d / "fields.h5");
  std::string kept;
  std::getline(in, kept);
  BOOST_TEST(kept == "not ours");
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(a_non_finite_value_is_a_solver_error) {
  const fs::path d = fresh("nan");
  io::Hdf5FieldWriter w(d / "fields.h5", d / "fields.xmf", "");
  w.begin(layout(3, false));
  std::vector<std::vector<double>> v(8, std::vector<double>(3, 0.0));
  v[1][2] = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::span<const double>> spans(v.begin(), v.end());
  const std::vector<double> x{0.0, 0.5, 1.0};
  BOOST_CHECK_THROW(w.write(0.0, x, spans), SolverError);
  fs::remove_all(d);
}
