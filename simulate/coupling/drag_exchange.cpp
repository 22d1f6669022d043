#include "simulate/coupling/drag_exchange.h"

#include "common/h5_rows.h"

namespace fbmr::coupling {

DragExchange::DragExchange(std::size_t cells) {
  for (auto& f : held_) f.assign(cells, 0.0);
}

void DragExchange::startResponse(std::span<const double> factor_kg_s, const fluid::GasSolver& gas) {
  const std::size_t n = held_[0].size();
  if (factor_.empty()) {
    factor_.assign(n, 0.0);
    for (int q = 0; q < 3; ++q) velocity0_[q].assign(n, 0.0), impulse_[q].assign(n, 0.0), stepForce_[q].assign(n, 0.0);
  }
  const std::span<const double> u[3] = {gas.velocitiesX(), gas.velocitiesY(), gas.velocitiesZ()};
  for (std::size_t c = 0; c < n; ++c) {
    const double k = factor_kg_s[c];
    factor_[c] = k;
    for (int q = 0; q < 3; ++q) {
      velocity0_[q][c] = u[q][c];
      if (k > 0.0) impulse_[q][c] = 0.0;
    }
  }
}

fluid::CellForce DragExchange::forceForStep(const fluid::GasSolver& gas) {
  if (!responding()) return {held_[0], held_[1], held_[2]};
  const double h = gas.config().timeStep_s;
  const std::span<const double> u[3] = {gas.velocitiesX(), gas.velocitiesY(), gas.velocitiesZ()};
  const std::size_t n = factor_.size();
  // (The AB3 weights of each source value sum to 1, so over the run h K_c (u_c - u_c,0) per step
  // is what the gas receives beyond the held force.)
  for (int q = 0; q < 3; ++q)
    for (std::size_t c = 0; c < n; ++c) {
      const double slip = u[q][c] - velocity0_[q][c];
      stepForce_[q][c] = held_[q][c] + factor_[c] * slip;
      impulse_[q][c] += h * factor_[c] * slip;
    }
  return {stepForce_[0], stepForce_[1], stepForce_[2]};
}

void DragExchange::save(hid_t g) const {
  if (!responding()) return;
  const std::size_t n = factor_.size();
  h5::writeDoubles(g, "factor", {n}, factor_.data(), "kg/s");
  h5::writeRows3(g, "velocity_at_refresh", velocity0_[0], velocity0_[1], velocity0_[2], "m/s");
  h5::writeRows3(g, "impulse", impulse_[0], impulse_[1], impulse_[2], "N s");
  h5::writeIndexScale(g, "cell", n);
  h5::writeComponentScale(g);
  h5::attachDimensionScales(g, "factor", {"cell"});
  for (const char* name : {"velocity_at_refresh", "impulse"}) h5::attachDimensionScales(g, name, {"cell", "component"});
}

void DragExchange::restore(hid_t g, const std::string& file) {
  if (!h5::exists(g, "factor")) {
    factor_.clear();
    return;
  }
  const std::size_t n = held_[0].size();
  factor_ = h5::readRows(g, "factor", n, file);
  h5::readRows3(g, "velocity_at_refresh", n, file, velocity0_[0], velocity0_[1], velocity0_[2]);
  h5::readRows3(g, "impulse", n, file, impulse_[0], impulse_[1], impulse_[2]);
  for (auto& f : stepForce_) f.assign(n, 0.0);
}

}  // namespace fbmr::coupling
