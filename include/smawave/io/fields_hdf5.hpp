#pragma once
// output.fields = "hdf5": the full fields of a rod run in fields.h5, streamed snapshot by
// snapshot (nothing of the series is held in memory), and fields.xmf beside it, an XDMF 2 file
// that ParaView and VisIt open as a time series of a 1D grid (docs/outputs.md).
//
// fields.h5 (HDF5 C API, serial; every call checked):
//   /time      [nt]      ms, extendible
//   /x         [n] (MOL: cell centres) or [nt, n] (MPM: particle positions per snapshot), m
//   /stress, /velocity, /strain, /eps_tr, /eps_p, /n, /R   [nt, n], float64; stress, R in MPa
//   /stage     [nt, n]   int8 (0 austenite_elastic, 1 transformation, 2 martensite_elastic,
//                        3 plastic, 4 mixed; attribute stage_names)
//   /connectivity [n-1, 2] int32 (the 1D grid's segments, for XDMF), /zeros [n] (its y and z)
// 2-D datasets are chunked (about 256 KiB a chunk) and deflate-compressed (level 1: on Fig. 10 at 2000 cells, level 4 saved under 1 % more) with shuffle; each has
// a "units" attribute; the root has "scene_toml" (the resolved scene, as manifest.json),
// "solver", "location" (cell | particle), "program" and "version".
// A failed HDF5 call throws InputError naming the file and the HDF5 function and message (the
// staged output is then removed: nothing half-written); a non-finite value is a SolverError
// (io::finite).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "smawave/core/fields.hpp"

namespace smawave::io {

class Hdf5FieldWriter final : public FieldSink {
 public:
  // h5: the HDF5 file to create; xmf: the XDMF file, written at end() (its HDF5 references
  // name h5 by its file name, so the two stay together). scene_toml: the resolved scene.
  Hdf5FieldWriter(std::filesystem::path h5, std::filesystem::path xmf, std::string scene_toml);
  ~Hdf5FieldWriter() override;
  Hdf5FieldWriter(const Hdf5FieldWriter&) = delete;
  Hdf5FieldWriter& operator=(const Hdf5FieldWriter&) = delete;

  void begin(const FieldLayout& layout) override;
  void write(double t, std::span<const double> x, std::span<const std::span<const double>> fields) override;
  void end() override;  // closes fields.h5 and writes fields.xmf

  std::size_t snapshots() const noexcept { return nt_; }
  const std::vector<double>& times_ms() const noexcept { return times_ms_; }

 private:
  struct Handles;  // the open HDF5 objects (RAII owners), in fields_hdf5.cpp
  void write_xdmf() const;

  std::filesystem::path h5_, xmf_;
  std::string scene_toml_;
  FieldLayout layout_;
  std::unique_ptr<Handles> h_;
  std::size_t nt_ = 0;
  std::vector<double> times_ms_;  // for fields.xmf (one double per snapshot)
  std::vector<double> row_;       // one converted row
};

}  // namespace smawave::io
