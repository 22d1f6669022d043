// The gas's side of the drag exchange (docs/physics.md 5.6, 5.7): the force sum_i w_ic F_d,i the
// particles of each cell exert on the gas, held from one refresh to the next, and, when a refresh
// spans several gas steps, its linear response to the gas's own velocity,
//   F_c(t) = F_c + K_c (u_c(t) - u_c,0),  K_c = sum_i w_ic k_i (kg/s), u_c,0 the velocity at the refresh,
// so that the gas's drag relaxation stays explicit over one gas step and not over the whole
// interval (hazard 17). The impulse the response gives beyond the held force,
//   J_c = sum over the interval's gas steps of h K_c (u_c - u_c,0)   (N s),
// is what the coupling hands to the particles at the next refresh (FluidCoupling).
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "common/h5.h"
#include "simulate/fluid/gas_solver.h"

namespace fbmr::coupling {

class DragExchange {
 public:
  explicit DragExchange(std::size_t cells);

  // The held force per cell (N), written by the coupling's spread of the drag at each refresh.
  std::array<std::vector<double>, 3>& heldForce() noexcept { return held_; }
  const std::array<std::vector<double>, 3>& heldForce() const noexcept { return held_; }

  bool responding() const noexcept { return !factor_.empty(); }
  // From now on the force follows the gas velocity with the factors K_c (kg/s), from the gas's
  // velocity now (its primitives current). Clears J_c in the cells with K_c > 0 (those whose
  // impulse the coupling has just handed on) and keeps it where K_c = 0 (no particles yet).
  void startResponse(std::span<const double> factor_kg_s, const fluid::GasSolver& gas);
  // The force on the gas for its next step from its current state (primitives current), and,
  // while responding, that step's impulse h K_c (u_c - u_c,0) added to J_c.
  fluid::CellForce forceForStep(const fluid::GasSolver& gas);
  // J_c per cell since it was last handed on (N s), x, y, z; empty before the first response.
  const std::array<std::vector<double>, 3>& responseImpulse() const noexcept { return impulse_; }

  // Checkpoints: K_c, u_c,0 and J_c (the held force is rebuilt from the particles' held drag).
  void save(hid_t group) const;
  void restore(hid_t group, const std::string& file);

 private:
  std::array<std::vector<double>, 3> held_;
  std::vector<double> factor_;                    // K_c (kg/s); empty: no response
  std::array<std::vector<double>, 3> velocity0_;  // u_c,0 (m/s)
  std::array<std::vector<double>, 3> impulse_;    // J_c (N s)
  std::array<std::vector<double>, 3> stepForce_;  // F_c + K_c (u_c - u_c,0) of the coming step (N)
};

}  // namespace fbmr::coupling
