// Two-way coupling of the gas (fluid::GasSolver) and the particles (dem::DemSystem), model A
// (docs/physics.md 5.1, 5.6, 5.7). Plugs into the DEM as an ExternalForce, so the contact code does not
// know about the gas.
//
// At each refresh (every K = fluid.coupling_interval_steps particle steps, a multiple of the gas
// step; K = 1, the default and the paper's, is every step), with the state at that step:
//   1. voidage eps_c from the particle positions (volume split, docs/physics.md 7.4);
//   2. eps_i, u_i, (grad p)_i interpolated to each particle with the same weights w_ic;
//   3. F_d,i = k_i (u_i - v_i), k_i = 3 pi mu d eps_i F(eps_i*, Re_i) (eps_i* = max(eps_i,
//      fluid.drag_voidage_min), each clip counted), and F_gradp,i = -V_i (grad p)_i (docs/physics.md 5.6);
//   4. S_p,c V_c = sum_i w_ic F_d,i with the same weights (so sum_c = sum_i to round-off, hazard 12).
// The particle forces F_d,i + F_gradp,i and the gas's source S_p,c are then held until the next
// refresh. Every fluid.steps_per_particle_step particle steps the gas takes one AB3 step.
// forces() returns the held force; the DEM's integrator adds it in its own pass (ExternalForce).
//
// When the interval spans several gas steps, the gas's source is not quite constant: it follows
// the gas's own velocity, S_p,c(t) = S_p,c + K_c (u_c(t) - u_c(t_refresh)) with K_c = sum_i w_ic k_i
// (the drag exchange, drag_exchange.h), so that the gas's drag relaxation (~0.1 ms in a dense bed) stays
// explicit over one gas step and not over the whole interval (hazard 17: a constant source over
// the interval diverged on a dense bed from dt beta / (eps rho_g) = 0.55 over the interval on, K = 34
// here). The impulse this response gives, J_c, goes to the particles over the next interval as a
// held force k_i sum_c w_ic J_c / (K_c T) (a cell left without particles keeps its J_c until some
// arrive): the particles and the gas exchange the same impulse, one interval late.
//
// K > 1 trades accuracy for time (pipelines/bench-coupling.sh measures both): the particles' forces lag
// their and the gas's velocities by up to K steps (K x 1.25 us against a particle drag relaxation
// time of ~0.2 s), the response's impulse reaches them one interval late, and the gas sees the
// voidage linearly interpolated in time between the last two refreshes (continuous, one interval
// late: a jump would be a pressure jump, hazard 19). As in CFD-DEM codes with a coupling interval
// (CFDEM's), the particles' fluid forces are constant over it.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "simulate/coupling/drag_exchange.h"
#include "simulate/dem/checkpoint_part.h"
#include "simulate/dem/external_force.h"
#include "simulate/fluid/drag/drag_registry.h"
#include "simulate/fluid/gas_solver.h"
#include "simulate/fluid/voidage.h"

namespace fbmr {
class Scene;
}

namespace fbmr::coupling {

struct CouplingDiagnostics {
  fluid::VoidageStats voidage;         // of the last refresh
  std::uint64_t dragVoidageClips = 0;  // drag evaluations (particle x refresh) whose voidage was clipped
  std::uint64_t gasSteps = 0;
  double dragForceZ_N = 0.0;                // sum_i F_d,i . e_z held since the last refresh
  double pressureForceZ_N = 0.0;            // sum_i F_gradp,i . e_z held since the last refresh
  double momentumExchangeResidual_N = 0.0;  // |sum_c S_p,c V_c - sum_i F_d,i| (hazard 12)
  // The z impulse the gas's drag response gave over the last interval and handed to the particles
  // at the last refresh (N s; 0 without the response, see FluidCoupling).
  double returnedImpulseZ_Ns = 0.0;
  double bedPressureDrop_pa = 0.0;  // p(distributor) - p(outlet) - gas head (docs/physics.md 9)
};

// Where the coupling's wall time goes (benchmarks): at refreshes the voidage (with the gas fields
// the particles read), the interpolation and drag (with the spread of the drag onto the cells);
// gas_s the gas steps. (Inside a DemSystem the held forces are added by its integrator.)
struct CouplingTimings {
  double voidage_s = 0, interpolateDrag_s = 0, gas_s = 0;
};

// A checkpoint holds the coupling's state in /checkpoint/coupling, the gas's in its subgroup gas
// (with the outlet's in gas/outlet) and the drag exchange's in drag_exchange (docs/formats.md).
class FluidCoupling : public dem::ExternalForce, public dem::CheckpointPart {
 public:
  // From the scene's [fluid] (and [gravity]) tables; particleTimeStep_s is the DEM step.
  FluidCoupling(const Scene& scene, double particleTimeStep_s);

  // Advances the coupling to the state's step (refresh, voidage, gas) and returns the particles'
  // held force F_i (N) for this step.
  dem::ParticleForces forces(const dem::ParticleState& state) override;
  // The held force of the last forces() call (N), rows as in the state.
  dem::ParticleForces heldForce() const noexcept { return {heldForce_.x, heldForce_.y, heldForce_.z}; }
  // Only when the next call refreshes: then every per-particle array is rebuilt from the state.
  bool rowsMayBeReordered() const override { return calls_ % static_cast<std::uint64_t>(refreshInterval_) == 0; }

  const fluid::CylindricalGrid& grid() const noexcept { return *grid_; }
  const fluid::GasSolver& gas() const noexcept { return *gas_; }
  const DragExchange& dragExchange() const noexcept { return exchange_; }
  const fluid::VoidageField& voidage() const noexcept { return voidage_; }
  const CouplingDiagnostics& diagnostics() const noexcept { return diag_; }
  const CouplingTimings& timings() const noexcept { return timings_; }
  int particleStepsPerGasStep() const noexcept { return stepsPerGasStep_; }
  const fluid::DragLaw& dragLaw() const noexcept { return *law_; }

  // Per-particle drag F_d,i of the last refresh (N), rows as in the state.
  const dem::Vec3Array& dragForce() const noexcept { return dragForce_; }

  void saveCheckpoint(hid_t group) const override;
  void restoreCheckpoint(hid_t group, const std::string& file) override;

 private:
  void refresh(const dem::ParticleState& state);  // steps 1-4 above
  // Step 1: the cell voidages (checked, capped at 1), given to the gas (the ramp's next end).
  std::vector<double> refreshVoidage(const dem::ParticleState& state);
  // Steps 2-4: the fields at each particle, its drag and pressure-gradient force, their spread.
  void interpolateDrag(const dem::ParticleState& state, const std::vector<double>& eps);
  void applyVoidage(int stepsSinceRefresh);  // the gas's voidage at this step (ramp)
  // cellF* = sum_i w_ic F_d,i of the held drag, given to the gas, and the momentum diagnostics;
  // withFactor: also cellFactor_ = K_c = sum_i w_ic k_i.
  void spreadDrag(bool withFactor);
  // The gas's drag response of the last interval to the particles (correctionForce_, added to
  // heldForce_), and the response restarted from this refresh (DragExchange::startResponse).
  void returnResponseImpulse(std::size_t particles);
  // Whether the gas's drag follows its own velocity between refreshes: only when it takes more than
  // one step per refresh (otherwise every gas step refreshes, and the response would be zero).
  bool dragResponds() const noexcept { return refreshInterval_ > stepsPerGasStep_; }
  void checkStartUp(const Scene& scene, double particleTimeStep_s) const;

  std::unique_ptr<fluid::CylindricalGrid> grid_;
  std::unique_ptr<fluid::GasSolver> gas_;
  DragExchange exchange_;  // the held per-cell force on the gas and its response
  fluid::VoidageField voidage_;
  const fluid::DragLaw* law_ = nullptr;
  double viscosity_pa_s_ = 0.0, dragVoidageMin_ = 0.3, voidageErrorBelow_ = 0.2;
  int stepsPerGasStep_ = 1;
  int refreshInterval_ = 1;                              // fluid.coupling_interval_steps
  std::vector<double> epsPrevious_, epsNext_, epsRamp_;  // cell voidage at the last two refreshes
  // At a refresh, per cell: eps, u (3, m/s), grad p (3, Pa/m), rho_g (kg/m^3), interleaved.
  static constexpr std::size_t c_cellFieldCount = 8;
  std::vector<double> cellFields_;
  fluid::SpreadScratch spreadScratch_;  // the drag's spread onto the cells
  dem::Vec3Array refreshPosition_;      // particle positions at the last refresh (checkpoints)
  bool weightsFromCheckpoint_ = false;  // restored: rebuild the weights from refreshPosition_
  std::uint64_t calls_ = 0;
  // Held between refreshes, per particle row (N): the drag F_d,i, the pressure-gradient force
  // -V_i (grad p)_i and their sum, the particle's fluid force.
  dem::Vec3Array dragForce_, pressureForce_, heldForce_;
  // With the drag's response (dragResponds): k_i of the last refresh (kg/s), the force that hands the
  // gas's response impulse of the previous interval to the particles (N, part of heldForce_), and per
  // cell K_c (kg/s) and J_c / (K_c T) (N s / (kg/s) / s = m/s, interleaved x, y, z).
  std::vector<double> dragFactor_, cellFactor_, cellReturn_;
  dem::Vec3Array correctionForce_;
  double particleTimeStep_s_ = 0.0;
  CouplingDiagnostics diag_;
  CouplingTimings timings_;
};

}  // namespace fbmr::coupling
