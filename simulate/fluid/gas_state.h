// What the gas solver advances (GasSolver), and all of it that a restart needs: the conserved
// variables per cell, their AB3 history and the gas-mass bookkeeping. It checkpoints itself as
// named datasets with units (docs/formats.md, "State files and checkpoints", /checkpoint/coupling/gas).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/h5.h"

namespace fbmr::fluid {

struct GasState {
  // Per cell, per unit cell volume: alpha = eps rho_g (kg/m^3), m = eps rho_g u (kg m^-2 s^-1),
  // and the voidage eps the gas sees (set from the particles).
  std::vector<double> alpha, mx, my, mz, eps;
  // The right-hand sides d/dt of alpha, m_x, m_y, m_z: rates[h][field][cell], h = 0 the current,
  // 1 the previous, 2 the one before (AB3, docs/physics.md 6.1).
  static constexpr int c_fields = 4;
  std::array<std::array<std::vector<double>, c_fields>, 3> rates;
  int historyDepth = 0;  // right-hand sides held for the next step (0-2)
  std::uint64_t steps = 0;
  // The gas-mass balance: net inflow (kg/s) of the last three steps, the mass at the start and
  // the AB3-integrated net inflow since (kg), so that M - M_0 - integrated inflow checks conservation.
  std::array<double, 3> netInflowHistory_kg_s{};
  double initialMass_kg = 0.0, integratedInflow_kg = 0.0;

  // Every field sized for `cells`, the gas at rest with voidage 1 (alpha and m zero).
  void resize(std::size_t cells);
  std::size_t cellCount() const noexcept { return alpha.size(); }
  // The rates one step older (the current ones become the previous ones).
  void ageRates() noexcept {
    std::swap(rates[2], rates[1]);
    std::swap(rates[1], rates[0]);
  }

  void save(hid_t group) const;
  // IoError naming the file and dataset if the group does not hold a state of this many cells.
  void restore(hid_t group, const std::string& file);
};

}  // namespace fbmr::fluid
