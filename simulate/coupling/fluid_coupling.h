// Two-way coupling of the gas (fluid::GasSolver) and the particles (dem::DemSystem), model A
// (physics.md 5.1, 5.6, 5.7). Plugs into the DEM as an ExternalForce, so the contact code does not
// know about the gas.
//
// Each particle step n (called by the DEM with the state at n, before it integrates):
//   on a gas step (every fluid.steps_per_particle_step particle steps):
//     1. voidage eps_c from the particle positions (volume split, physics.md 7.4);
//     2. eps_i, u_i, (grad p)_i interpolated to each particle with the same weights w_ic;
//     3. the drag factor k_i = 3 pi mu d eps_i F(eps_i*, Re_i) (eps_i* = max(eps_i, fluid.drag_voidage_min),
//        each clip counted) - kept until the next gas step;
//   every particle step: F_d,i = k_i (u_i - v_i) with the current v_i, F_gradp,i = -V_i (grad p)_i,
//     i.e. F_i = c_i - k_i v_i with c_i = k_i u_i + F_gradp,i fixed at the refresh;
//   on a gas step: S_p,c V_c = sum_i w_ic F_d,i spread with the same weights (so sum_c = sum_i to
//     round-off, hazard 12), as A_c - sum_i w_ic k_i v_i with A_c = sum_i w_ic k_i u_i spread at the
//     refresh; then one gas AB3 step of fluid.steps_per_particle_step x dt.
// Inside a DemSystem the particle force c_i - k_i v_i is added by the DEM's integrator in its own
// pass (ExternalForce::deferLinearForce); called on its own, addForces adds it to `force`.
// Particles see gas fields that are frozen between gas steps; with one gas step per particle
// step (the paper's, the default) every quantity is current.
//
// fluid.coupling_interval_steps = K > 1 trades accuracy for time: steps 1-3 run every K particle
// steps only (the weights, the interpolated gas fields and the drag factors are kept for K steps,
// particles move ~K um), and the gas sees the voidage linearly interpolated in time between the
// last two refreshes (continuous, one interval late). The drag force still uses each step's
// particle velocity, and the back-coupling uses the same weights, so momentum stays exact.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "simulate/dem/external_force.h"
#include "simulate/fluid/drag/drag_registry.h"
#include "simulate/fluid/gas_solver.h"
#include "simulate/fluid/voidage.h"

namespace fbmr {
class Scene;
}

namespace fbmr::coupling {

struct CouplingDiagnostics {
  fluid::VoidageStats voidage;            // of the last gas step
  std::uint64_t dragVoidageClips = 0;     // particle-steps whose drag voidage was clipped (cumulative)
  std::uint64_t gasSteps = 0;
  double dragForceZ_N = 0.0;              // sum_i F_d,i . e_z at the last gas step
  double pressureForceZ_N = 0.0;          // sum_i F_gradp,i . e_z at the last gas step
  double momentumExchangeResidual_N = 0.0;  // |sum_c S_p,c V_c - sum_i F_d,i| (hazard 12)
  double bedPressureDrop_pa = 0.0;        // p(distributor) - p(outlet) - gas head (physics.md 9)
};

// Where the coupling's wall time goes (benchmarks): forces_s the particle forces when addForces adds
// them itself (not inside a DemSystem, whose integrator adds them), spread_s the spread of the
// particle forces onto the cells on gas steps.
struct CouplingTimings {
  double voidage_s = 0, interpolateDrag_s = 0, forces_s = 0, spread_s = 0, gas_s = 0;
};

class FluidCoupling : public dem::ExternalForce {
 public:
  // From the scene's [fluid] (and [gravity]) tables; particleTimeStep_s is the DEM step.
  FluidCoupling(const Scene& scene, double particleTimeStep_s);

  void addForces(const dem::ParticleState& state, dem::Vec3Array& force) override;
  bool deferLinearForce() override {
    deferred_ = true;
    return true;
  }
  dem::LinearVelocityForce linearForce() const override { return {factor_, constX_, constY_, constZ_}; }
  // Only when the next call refreshes: then every per-particle array is rebuilt from the state.
  bool rowsMayBeReordered() const override {
    return calls_ % static_cast<std::uint64_t>(refreshInterval_) == 0;
  }

  const fluid::CylindricalGrid& grid() const noexcept { return *grid_; }
  const fluid::GasSolver& gas() const noexcept { return *gas_; }
  fluid::GasSolver& mutableGas() noexcept { return *gas_; }
  const fluid::VoidageField& voidage() const noexcept { return voidage_; }
  const CouplingDiagnostics& diagnostics() const noexcept { return diag_; }
  const CouplingTimings& timings() const noexcept { return timings_; }
  int particleStepsPerGasStep() const noexcept { return stepsPerGasStep_; }
  const fluid::DragLaw& dragLaw() const noexcept { return *law_; }

  // Per-particle pressure-gradient force of the last refresh (N), rows as in the state.
  const dem::Vec3Array& pressureForce() const noexcept { return pressureForce_; }
  // The per-cell force sum_i w_ic F_d,i given to the gas at the last gas step (N).
  const std::vector<double>& cellForceZ() const noexcept { return cellFz_; }

  // Checkpoint contents: the gas state and the per-particle fields frozen between gas steps.
  std::vector<double> saveState() const;
  void restoreState(std::span<const double> saved);

 private:
  void refresh(const dem::ParticleState& state);  // steps 1-3 above
  void applyVoidage(int stepsSinceRefresh);        // the gas's voidage at this step (ramp)
  // Gas steps: cellF* = sum_i w_ic F_d,i = A_c - sum_i w_ic k_i v_i, and the momentum diagnostics.
  void spreadParticleForces(const dem::ParticleState& state);
  // At a refresh (and after a restart): c_i = k_i u_i + F_gradp,i, and A_c = sum_i w_ic k_i u_i.
  void formFrozenForces();
  void checkStartUp(const Scene& scene, double particleTimeStep_s) const;

  std::unique_ptr<fluid::CylindricalGrid> grid_;
  std::unique_ptr<fluid::GasSolver> gas_;
  fluid::VoidageField voidage_;
  const fluid::DragLaw* law_ = nullptr;
  double viscosity_pa_s_ = 0.0, dragVoidageMin_ = 0.3, voidageErrorBelow_ = 0.2;
  int stepsPerGasStep_ = 1;
  int refreshInterval_ = 1;  // fluid.coupling_interval_steps
  std::vector<double> epsPrevious_, epsNext_, epsRamp_;  // cell voidage at the last two refreshes
  std::vector<double> blockSums_;    // [block][cell][x, y, z] (N); zeros between spreads
  std::vector<std::size_t> blockCells_;  // [block][first, end): the cells each block touched
  // At a refresh, per cell: eps, u (3, m/s), grad p (3, Pa/m), rho_g (kg/m^3), interleaved.
  static constexpr std::size_t c_cellFieldCount = 8;
  std::vector<double> cellFields_;
  std::vector<double> blockTotals_;  // [block][x, y, z]: the particle sums of what was spread (N)
  dem::Vec3Array refreshPosition_;     // particle positions at the last refresh (checkpoints)
  bool weightsFromCheckpoint_ = false;  // restored: rebuild the weights from refreshPosition_
  std::uint64_t calls_ = 0;
  // Frozen between refreshes, per particle row: drag factor k_i (kg/s), gas velocity u_i (m/s) at
  // the particle; the pressure-gradient force -V_i (grad p)_i (N) is pressureForce_.
  std::vector<double> factor_, gasUx_, gasUy_, gasUz_;
  dem::Vec3Array pressureForce_;
  std::vector<double> constX_, constY_, constZ_;           // c_i = k_i u_i + F_gradp,i (N)
  std::vector<double> frozenCellX_, frozenCellY_, frozenCellZ_;  // A_c = sum_i w_ic k_i u_i (N)
  double frozenSumX_ = 0, frozenSumY_ = 0, frozenSumZ_ = 0;  // sum_i k_i u_i (N)
  double pressureSumZ_ = 0;                                // sum_i F_gradp,i . e_z (N)
  bool deferred_ = false;            // a DemSystem's integrator adds c_i - k_i v_i
  std::vector<double> cellFx_, cellFy_, cellFz_;
  CouplingDiagnostics diag_;
  CouplingTimings timings_;
};

}  // namespace fbmr::coupling
