#pragma once
// The rod solvers' side of output.fields (include/smawave/core/fields.hpp): one snapshot's
// buffers of the eight fields, filled point by point and handed to the sink. MOL and MPM share
// it; it holds one snapshot only (the sink writes it out), never the series.
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "smawave/core/fields.hpp"
#include "smawave/material/model.hpp"

namespace smawave::rod {

class FieldBuffers {
 public:
  // sink = nullptr: no fields (every call is then a no-op and allocates nothing).
  FieldBuffers(FieldSink* sink, std::string solver, std::string location, std::size_t points, bool moving,
               std::size_t snapshots)
      : sink_(sink) {
    if (!sink_) return;
    FieldLayout lay;
    lay.solver = std::move(solver);
    lay.location = std::move(location);
    lay.points = points;
    lay.moving = moving;
    lay.snapshots = snapshots;
    lay.fields = rod_field_infos();
    buf_.assign(lay.fields.size(), std::vector<double>(points, 0.0));
    sink_->begin(lay);
  }
  bool active() const noexcept { return sink_ != nullptr; }

  // Point i: its stress, velocity and strain, and (model != nullptr: an inelastic scene) its
  // internal variables, martensite fraction and stage at the strain rate eps_dot.
  void set(std::size_t i, double stress, double velocity, double strain, const State1D& y,
           const Model1D* model, double eps_dot) noexcept {
    buf_[0][i] = stress;
    buf_[1][i] = velocity;
    buf_[2][i] = strain;
    buf_[3][i] = y.eps_tr;
    buf_[4][i] = y.eps_p;
    buf_[5][i] = model ? model->n(y) : 0.0;
    buf_[6][i] = y.R;
    buf_[7][i] = model ? static_cast<int>(model->stage(y, eps_dot)) : 0.0;
  }

  void emit(double t, std::span<const double> x) {
    std::vector<std::span<const double>> f(buf_.begin(), buf_.end());
    sink_->write(t, x, f);
  }
  void end() {
    if (sink_) sink_->end();
  }

 private:
  FieldSink* sink_;
  std::vector<std::vector<double>> buf_;
};

}  // namespace smawave::rod
