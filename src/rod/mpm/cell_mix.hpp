#pragma once
// solver.mpm_cell_mix (docs/mpm.md, "Ringing behind a shock"): after the constitutive update the
// particles of one reference cell (particles_per_cell consecutive points) move the fraction a of
// the way to their volume-weighted mean constitutive state. The sum of V_p sigma_p over the cell
// (what the grid sees of it) is kept; the odd-even difference of the particles' inelastic
// histories, which the grid cannot see, is removed. The stored energy this takes away is counted
// as dissipated.
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "smawave/material/model.hpp"

namespace smawave::mpm {

struct CellMix {
  double fraction = 0.0;    // a: 0 = off, 1 = one state per reference cell
  std::size_t group = 2;    // particles per reference cell
  double dissipated = 0.0;  // J, stored energy removed so far

  bool on() const noexcept { return fraction > 0.0; }

  // Whether the cells of particles [0, n) fall whole into blocks of `block` particles (then
  // apply_range() can run per block, on the block's thread).
  bool whole_cells_in(std::size_t block) const noexcept { return group > 0 && block % group == 0; }

  // Mixes state (weights V, the current volumes), writes the new stresses into sigma and returns
  // the largest modulus of the mixed states; energy_volume(p) is the volume of the energy audit.
  template <class EnergyVolume>
  double apply(std::vector<State1D>& state, const std::vector<double>& V, EnergyVolume&& energy_volume,
               std::vector<double>& sigma, const Model1D& model) {
    double removed = 0.0;
    const double E_max = apply_range(state, V, energy_volume, sigma, model, 0, state.size(), removed);
    dissipated += removed;
    return E_max;
  }
  // The same on the cells that start in [lo, hi) (lo a multiple of group); the stored energy it
  // takes away is added to `removed` (J), not to `dissipated`.
  template <class EnergyVolume>
  double apply_range(std::vector<State1D>& state, const std::vector<double>& V, EnergyVolume&& energy_volume,
                     std::vector<double>& sigma, const Model1D& model, std::size_t lo, std::size_t hi,
                     double& removed) const {
    const std::size_t n = state.size();
    double E_max = 0.0;
    for (std::size_t p0 = lo; p0 < hi; p0 += group) {
      const std::size_t p1 = std::min(n, p0 + group);
      if (p1 - p0 == 2) {
        E_max = std::max(E_max, mix_pair(state[p0], state[p0 + 1], V[p0], V[p0 + 1], energy_volume(p0),
                                         energy_volume(p0 + 1), sigma[p0], sigma[p0 + 1], model, removed));
        continue;
      }
      std::array<double, State1D::size> mean{};
      std::array<bool, State1D::size> same;
      same.fill(true);
      const auto y0 = state[p0].pack();
      double W = 0.0, U0 = 0.0, U1 = 0.0;
      for (std::size_t p = p0; p < p1; ++p) {
        const auto y = state[p].pack();
        for (int k = 0; k < State1D::size; ++k) {
          mean[k] += V[p] * y[k];
          same[k] = same[k] && y[k] == y0[k];
        }
        W += V[p];
      }
      if (std::all_of(same.begin(), same.end(), [](bool b) { return b; })) {
        E_max = std::max(E_max, model.modulus(state[p0]));
        continue;  // one state already (e.g. the rod ahead of the first wave)
      }
      for (std::size_t p = p0; p < p1; ++p) U0 += energy_volume(p) * model.stored_energy(state[p], model.modulus(state[p]));
      for (double& v : mean) v /= W;
      for (std::size_t p = p0; p < p1; ++p) {
        auto y = state[p].pack();
        // A component the group shares stays exact: a mean of equal values can round below them,
        // and a saturated eps_tr = eps_m rounded down flows again (at Z = 0.1 MPa the audit's
        // end-of-step dissipation rate of such a point was 1e18 W/m^3).
        for (int k = 0; k < State1D::size; ++k)
          if (!same[k]) y[k] += fraction * (mean[k] - y[k]);
        state[p] = State1D::unpack(y.data());
        sigma[p] = state[p].stress;
        // (The modulus once: the bound of the step and the stored energy's.)
        const double E = model.modulus(state[p]);
        U1 += energy_volume(p) * model.stored_energy(state[p], E);
        E_max = std::max(E_max, E);
      }
      removed += U0 - U1;
    }
    return E_max;
  }

 private:
  // apply_range()'s cell of two particles (the default two per cell), its operations in the same
  // order, the same values bit for bit: fixed-size loops over the six components without the
  // general cell's arrays of flags (callgrind, Fig. 10 at 1000 cells: docs/perf/mpm.md session 10).
  double mix_pair(State1D& s0, State1D& s1, double V0, double V1, double ev0, double ev1, double& sigma0,
                  double& sigma1, const Model1D& model, double& removed) const noexcept {
    constexpr int N = State1D::size;
    const auto y0 = s0.pack(), y1 = s1.pack();
    unsigned differ = 0;  // bit k: component k differs (or is not a number)
    for (int k = 0; k < N; ++k) differ |= static_cast<unsigned>(!(y0[k] == y0[k] && y1[k] == y0[k])) << k;
    if (differ == 0) return model.modulus(s0);
    double mean[N];
    const double W = (0.0 + V0) + V1;
    for (int k = 0; k < N; ++k) mean[k] = ((0.0 + V0 * y0[k]) + V1 * y1[k]) / W;
    const double U0 = (0.0 + ev0 * model.stored_energy(s0, model.modulus(s0))) + ev1 * model.stored_energy(s1, model.modulus(s1));
    double E_max = 0.0, U1 = 0.0;
    auto mixed = [&](const std::array<double, N>& y, State1D& s, double& sigma, double ev) {
      double z[N];
      for (int k = 0; k < N; ++k) z[k] = (differ >> k) & 1u ? y[k] + fraction * (mean[k] - y[k]) : y[k];
      s = State1D::unpack(z);
      sigma = s.stress;
      const double E = model.modulus(s);
      U1 += ev * model.stored_energy(s, E);
      E_max = std::max(E_max, E);
    };
    mixed(y0, s0, sigma0, ev0);
    mixed(y1, s1, sigma1, ev1);
    removed += U0 - U1;
    return E_max;
  }
};

}  // namespace smawave::mpm
