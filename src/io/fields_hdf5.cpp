// output.fields = "hdf5": fields.h5 streamed as the run goes and fields.xmf beside it
// (include/smawave/io/fields_hdf5.hpp). HDF5's C API behind RAII owners; every call's return
// value is checked and a failure becomes an InputError with HDF5's own message. HDF5 reports
// errors through its error stack, never by exceptions, and takes no callbacks of ours except
// the error walk, which cannot throw.
#include "smawave/io/fields_hdf5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/io/output.hpp"

namespace smawave::io {
namespace fs = std::filesystem;

namespace {

// The innermost message of HDF5's error stack of this thread (H5Ewalk2 callback: no throw).
herr_t keep_message(unsigned n, const H5E_error2_t* e, void* data) noexcept {
  try {
    auto* out = static_cast<std::string*>(data);
    if (n == 0 && e && e->desc) *out = e->desc;
  } catch (...) {
  }
  return 0;
}

std::string hdf5_message() {
  std::string msg;
  if (H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, keep_message, &msg) < 0 || msg.empty())
    msg = "no HDF5 error message";
  H5Eclear2(H5E_DEFAULT);
  return msg;
}

// A failed call: the file, the function and HDF5's message (exit 2, the stage is removed).
[[noreturn]] void fail(const fs::path& file, const char* function) {
  throw InputError("", "--out", file.string(),
                   fmt::format("cannot write the HDF5 fields: {} failed: {}", function, hdf5_message()));
}

// One owned HDF5 identifier and its close function.
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*closer)(hid_t)) noexcept : id_(id), close_(closer) {}
  Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  ~Id() { reset(); }
  hid_t get() const noexcept { return id_; }
  // Close now and report a failed close (a file's close flushes it: its failure matters).
  herr_t close() noexcept {
    herr_t rc = 0;
    if (id_ >= 0 && close_) rc = close_(id_);
    id_ = H5I_INVALID_HID;
    return rc;
  }

 private:
  void reset() noexcept { (void)close(); }
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

struct Checker {
  const fs::path& file;
  Id operator()(hid_t id, herr_t (*closer)(hid_t), const char* function) const {
    if (id < 0) fail(file, function);
    return Id(id, closer);
  }
  void operator()(herr_t rc, const char* function) const {
    if (rc < 0) fail(file, function);
  }
};

// Output units: ms, MPa as in every other file of a run (docs/outputs.md); SI otherwise.
struct OutUnit {
  std::string name;
  double scale;
};
OutUnit out_unit(const std::string& si) {
  if (si == "Pa") return {"MPa", 1e-6};
  if (si == "stage") return {"stage index", 1.0};
  return {si, 1.0};
}

void string_attribute(const Checker& ok, hid_t obj, const char* name, const std::string& value) {
  // A variable-length UTF-8 string (h5py reads it as str).
  Id type = ok(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy");
  ok(H5Tset_size(type.get(), H5T_VARIABLE), "H5Tset_size");
  ok(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset");
  Id space = ok(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  Id attr = ok(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "H5Acreate2");
  const char* v = value.c_str();
  ok(H5Awrite(attr.get(), type.get(), &v), "H5Awrite");
}

// /time [nt], extended by one value per snapshot, in ms.
Id create_time(const Checker& ok, hid_t f) {
  const hsize_t d1[1] = {0}, m1[1] = {H5S_UNLIMITED}, c1[1] = {1024};
  Id dcpl1 = ok(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate");
  ok(H5Pset_chunk(dcpl1.get(), 1, c1), "H5Pset_chunk");
  Id sp = ok(H5Screate_simple(1, d1, m1), H5Sclose, "H5Screate_simple");
  Id time = ok(H5Dcreate2(f, "time", H5T_IEEE_F64LE, sp.get(), H5P_DEFAULT, dcpl1.get(), H5P_DEFAULT), H5Dclose,
               "H5Dcreate2");
  string_attribute(ok, time.get(), "units", "ms");
  return time;
}

// The 1D grid for XDMF: segment k joins points k and k + 1 (points stay ordered along the rod),
// and the zero y, z coordinates.
void write_grid(const Checker& ok, hid_t f, std::size_t points) {
  const auto n = static_cast<hsize_t>(points);
  std::vector<std::int32_t> conn(2 * (points - 1));
  for (std::size_t k = 0; k + 1 < points; ++k) {
    conn[2 * k] = static_cast<std::int32_t>(k);
    conn[2 * k + 1] = static_cast<std::int32_t>(k + 1);
  }
  const hsize_t dc[2] = {n - 1, 2};
  Id sp = ok(H5Screate_simple(2, dc, nullptr), H5Sclose, "H5Screate_simple");
  Id ds = ok(H5Dcreate2(f, "connectivity", H5T_STD_I32LE, sp.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "H5Dcreate2");
  ok(H5Dwrite(ds.get(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, conn.data()), "H5Dwrite");
  const std::vector<double> zeros(points, 0.0);
  const hsize_t dz[1] = {n};
  Id spz = ok(H5Screate_simple(1, dz, nullptr), H5Sclose, "H5Screate_simple");
  Id dsz = ok(H5Dcreate2(f, "zeros", H5T_IEEE_F64LE, spz.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
              "H5Dcreate2");
  ok(H5Dwrite(dsz.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data()), "H5Dwrite");
}

// One field's dataset [nt, n], extended by one row per snapshot.
struct Series {
  std::string name;
  double scale = 1.0;
  bool stage = false;
  Id ds;
};

}  // namespace

struct Hdf5FieldWriter::Handles {
  Id file, time;
  Id x;                      // [n] or [nt, n]
  std::vector<Series> series;
  std::size_t chunk_rows = 1;
};

Hdf5FieldWriter::Hdf5FieldWriter(fs::path h5, fs::path xmf, std::string scene_toml)
    : h5_(std::move(h5)), xmf_(std::move(xmf)), scene_toml_(std::move(scene_toml)) {}

Hdf5FieldWriter::~Hdf5FieldWriter() = default;

void Hdf5FieldWriter::begin(const FieldLayout& layout) {
  if (h_) throw InternalError("Hdf5FieldWriter::begin called twice");
  if (layout.points < 2) throw InternalError("Hdf5FieldWriter: a 1D grid needs at least 2 points");
  const Checker ok{h5_};
  ok(H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr), "H5Eset_auto2");  // we report errors; HDF5 prints none
  layout_ = layout;
  auto h = std::make_unique<Handles>();
  h->file = ok(H5Fcreate(h5_.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "H5Fcreate");
  const hid_t f = h->file.get();
  const auto n = static_cast<hsize_t>(layout.points);
  // Chunks of about 256 KiB (the default chunk cache of 1 MiB per dataset holds the chunk being
  // filled, so each chunk is compressed once): whole rows up to 32768 points, a part row beyond.
  const hsize_t chunk_n = std::min<hsize_t>(n, 32768);
  h->chunk_rows = std::clamp<std::size_t>(262144 / (8 * static_cast<std::size_t>(chunk_n)), 1, 1024);
  if (layout.snapshots > 0) h->chunk_rows = std::min(h->chunk_rows, layout.snapshots);
  const hsize_t chunk2[2] = {static_cast<hsize_t>(h->chunk_rows), chunk_n};

  Id dcpl2 = ok(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate");
  ok(H5Pset_chunk(dcpl2.get(), 2, chunk2), "H5Pset_chunk");
  ok(H5Pset_shuffle(dcpl2.get()), "H5Pset_shuffle");
  ok(H5Pset_deflate(dcpl2.get(), 1), "H5Pset_deflate");
  const hsize_t dims2[2] = {0, n}, max2[2] = {H5S_UNLIMITED, n};
  Id space2 = ok(H5Screate_simple(2, dims2, max2), H5Sclose, "H5Screate_simple");
  auto units_attribute = [&](hid_t ds, const std::string& u) { string_attribute(ok, ds, "units", u); };

  h->time = create_time(ok, f);
  // /x: [nt, n] for moving points, else [n] written at the first snapshot.
  if (layout.moving) {
    h->x = ok(H5Dcreate2(f, "x", H5T_IEEE_F64LE, space2.get(), H5P_DEFAULT, dcpl2.get(), H5P_DEFAULT), H5Dclose,
              "H5Dcreate2");
  } else {
    const hsize_t d1[1] = {n};
    Id sp = ok(H5Screate_simple(1, d1, nullptr), H5Sclose, "H5Screate_simple");
    h->x = ok(H5Dcreate2(f, "x", H5T_IEEE_F64LE, sp.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
              "H5Dcreate2");
  }
  units_attribute(h->x.get(), "m");
  string_attribute(ok, h->x.get(), "meaning",
                   layout.moving ? "current particle positions, one row per snapshot" : "cell centres");
  // The fields.
  for (const auto& fi : layout.fields) {
    Series s;
    s.name = fi.name;
    const OutUnit u = out_unit(fi.unit);
    s.scale = u.scale;
    s.stage = fi.unit == "stage";
    s.ds = ok(H5Dcreate2(f, fi.name.c_str(), s.stage ? H5T_STD_I8LE : H5T_IEEE_F64LE, space2.get(), H5P_DEFAULT,
                         dcpl2.get(), H5P_DEFAULT),
              H5Dclose, "H5Dcreate2");
    units_attribute(s.ds.get(), u.name);
    if (s.stage)
      string_attribute(ok, s.ds.get(), "stage_names",
                       "0 austenite_elastic, 1 transformation, 2 martensite_elastic, 3 plastic, 4 mixed");
    h->series.push_back(std::move(s));
  }
  write_grid(ok, f, layout.points);
  string_attribute(ok, f, "program", "smawave");
  string_attribute(ok, f, "version", version_string());
  string_attribute(ok, f, "solver", layout.solver);
  string_attribute(ok, f, "location", layout.location);
  string_attribute(ok, f, "scene_toml", scene_toml_);
  row_.resize(layout.points);
  h_ = std::move(h);
}

void Hdf5FieldWriter::write(double t, std::span<const double> x, std::span<const std::span<const double>> fields) {
  if (!h_) throw InternalError("Hdf5FieldWriter::write before begin");
  const std::size_t n = layout_.points;
  if (x.size() != n || fields.size() != h_->series.size())
    throw InternalError("Hdf5FieldWriter::write: the snapshot does not match the layout");
  const Checker ok{h5_};
  const hsize_t row = static_cast<hsize_t>(nt_);
  const double t_ms = units::s_to_ms(finite(t, "field time"));
  // One row [1, n] of a 2-D dataset: extend, select, write.
  const hsize_t count[2] = {1, static_cast<hsize_t>(n)};
  Id mem = ok(H5Screate_simple(2, count, nullptr), H5Sclose, "H5Screate_simple");
  auto append = [&](hid_t ds, const double* values) {
    const hsize_t dims[2] = {row + 1, static_cast<hsize_t>(n)}, start[2] = {row, 0};
    ok(H5Dset_extent(ds, dims), "H5Dset_extent");
    Id fspace = ok(H5Dget_space(ds), H5Sclose, "H5Dget_space");
    ok(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), "H5Sselect_hyperslab");
    ok(H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem.get(), fspace.get(), H5P_DEFAULT, values), "H5Dwrite");
  };
  for (std::size_t i = 0; i < n; ++i) finite(x[i], "field position");
  if (layout_.moving) append(h_->x.get(), x.data());
  else if (nt_ == 0)
    ok(H5Dwrite(h_->x.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data()), "H5Dwrite");
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const Series& s = h_->series[k];
    if (fields[k].size() != n) throw InternalError("Hdf5FieldWriter::write: a field has the wrong size");
    for (std::size_t i = 0; i < n; ++i) row_[i] = finite(fields[k][i], s.name) * s.scale;
    append(s.ds.get(), row_.data());  // stage: HDF5 converts the indices to int8
  }
  {
    const hsize_t dims[1] = {row + 1}, start[1] = {row}, one[1] = {1};
    ok(H5Dset_extent(h_->time.get(), dims), "H5Dset_extent");
    Id fspace = ok(H5Dget_space(h_->time.get()), H5Sclose, "H5Dget_space");
    Id m1 = ok(H5Screate_simple(1, one, nullptr), H5Sclose, "H5Screate_simple");
    ok(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, one, nullptr), "H5Sselect_hyperslab");
    ok(H5Dwrite(h_->time.get(), H5T_NATIVE_DOUBLE, m1.get(), fspace.get(), H5P_DEFAULT, &t_ms), "H5Dwrite");
  }
  times_ms_.push_back(t_ms);
  ++nt_;
}

void Hdf5FieldWriter::end() {
  if (!h_) throw InternalError("Hdf5FieldWriter::end before begin");
  const Checker ok{h5_};
  for (auto& s : h_->series) ok(s.ds.close(), "H5Dclose");
  ok(h_->x.close(), "H5Dclose");
  ok(h_->time.close(), "H5Dclose");
  ok(h_->file.close(), "H5Fclose");
  h_.reset();
  write_xdmf();
}

void Hdf5FieldWriter::write_xdmf() const {
  const std::string h5 = h5_.filename().string();
  const std::size_t n = layout_.points;
  // Streamed to the file: one Grid per snapshot, nothing of the series held in memory.
  auto out = open_out(xmf_);
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n <Domain>\n";
  out << fmt::format("  <Grid Name=\"rod_{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n", layout_.location);
  auto hdf = [&](const std::string& ds, const std::string& dims, const char* type) {
    return fmt::format("<DataItem Dimensions=\"{}\" {} Format=\"HDF\">{}:/{}</DataItem>", dims, type, h5, ds);
  };
  auto row = [&](const std::string& ds, std::size_t k, const char* type) {
    return fmt::format(
        "<DataItem ItemType=\"HyperSlab\" Dimensions=\"1 {n}\" Type=\"HyperSlab\">"
        "<DataItem Dimensions=\"3 2\" Format=\"XML\">{k} 0 1 1 1 {n}</DataItem>{inner}</DataItem>",
        fmt::arg("n", n), fmt::arg("k", k), fmt::arg("inner", hdf(ds, fmt::format("{} {}", nt_, n), type)));
  };
  const char* f64 = "NumberType=\"Float\" Precision=\"8\"";
  const char* i8 = "NumberType=\"Char\" Precision=\"1\"";
  for (std::size_t k = 0; k < nt_; ++k) {
    out << fmt::format("   <Grid Name=\"t{}\" GridType=\"Uniform\">\n    <Time Value=\"{:.17g}\" />\n", k, times_ms_[k]);
    out << fmt::format("    <Topology TopologyType=\"Polyline\" NumberOfElements=\"{}\" NodesPerElement=\"2\">{}</Topology>\n",
                       n - 1, hdf("connectivity", fmt::format("{} 2", n - 1), "NumberType=\"Int\" Precision=\"4\""));
    // X_Y_Z with y = z = 0: ParaView 5.11's XDMF Reader reads it; its Xdmf3 Reader crashed on X_Y.
    const std::string zeros = hdf("zeros", std::to_string(n), f64);
    out << fmt::format("    <Geometry GeometryType=\"X_Y_Z\">{}{}{}</Geometry>\n",
                       layout_.moving ? row("x", k, f64) : hdf("x", std::to_string(n), f64), zeros, zeros);
    for (const auto& fi : layout_.fields)
      out << fmt::format("    <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n", fi.name,
                         row(fi.name, k, fi.unit == "stage" ? i8 : f64));
    out << "   </Grid>\n";
  }
  out << "  </Grid>\n </Domain>\n</Xdmf>\n";
  out.close();
  if (!out) throw InputError("", "--out", xmf_.string(), "cannot write the file");
}

}  // namespace smawave::io
