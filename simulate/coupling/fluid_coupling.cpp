#include "simulate/coupling/fluid_coupling.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/errors.h"
#include "common/format.h"
#include "common/scene.h"
#include "simulate/fluid/acoustic_courant.h"
#include "simulate/fluid/drag/drag_laws.h"
#include "simulate/fluid/weight_spread.h"

namespace fbmr::coupling {
namespace {

// Explicit-step limit of docs/physics.md 6.3 (hazard 17; hazard 16's is fluid::c_maxAcousticCourant).
constexpr double c_maxDragRelaxation = 0.54;  // dt beta / (eps rho_g): AB3 real-axis limit 6/11

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

FluidCoupling::FluidCoupling(const Scene& scene, double particleTimeStep_s)
    : grid_(std::make_unique<fluid::CylindricalGrid>(fluid::CylindricalGrid::fromScene(scene))),
      exchange_(grid_->cellCount()),
      voidage_(*grid_, fluid::VoidageOptions::fromScene(scene)) {
  stepsPerGasStep_ = static_cast<int>(scene.getInt("fluid.steps_per_particle_step"));
  // The refresh happens on gas steps: an interval shorter than the gas step means every gas step.
  refreshInterval_ = std::max(static_cast<int>(scene.getInt("fluid.coupling_interval_steps")), stepsPerGasStep_);
  if (refreshInterval_ % stepsPerGasStep_ != 0)
    throw InputError(scene.where("fluid.coupling_interval_steps") + " = " + std::to_string(refreshInterval_) +
                     ": must be a multiple of fluid.steps_per_particle_step = " + std::to_string(stepsPerGasStep_) +
                     " (the voidage is refreshed on gas steps)");
  gas_ = std::make_unique<fluid::GasSolver>(
      *grid_, fluid::GasConfig::fromScene(scene, *grid_, stepsPerGasStep_ * particleTimeStep_s));
  law_ = &fluid::dragLawFromScene(scene);
  viscosity_pa_s_ = gas_->config().gas.viscosity_pa_s;
  dragVoidageMin_ = scene.getDouble("fluid.drag_voidage_min");
  voidageErrorBelow_ = scene.getDouble("fluid.voidage_error_below");
  const std::size_t cells = grid_->cellCount();
  epsRamp_.assign(cells, 1.0);
  particleTimeStep_s_ = particleTimeStep_s;
  if (dragResponds()) cellFactor_.assign(cells, 0.0), cellReturn_.assign(3 * cells, 0.0);
  checkStartUp(scene, particleTimeStep_s);
}

void FluidCoupling::checkStartUp(const Scene& scene, double particleTimeStep_s) const {
  const fluid::GasConfig& g = gas_->config();
  const double c = g.gas.isothermalSoundSpeed_m_s();
  const double uMax = *std::max_element(g.inletInterstitial_m_s.begin(), g.inletInterstitial_m_s.end());
  const double dMin = gas_->faces().shortestDistance_m();
  const double courant = (c + uMax) * g.timeStep_s / dMin;
  const std::string steps =
      "integration.time_step_s x fluid.steps_per_particle_step = " + formatted("%.4g", particleTimeStep_s) + " s x " +
      std::to_string(stepsPerGasStep_);
  if (courant > fluid::c_maxAcousticCourant)
    throw InputError(scene.where("fluid.steps_per_particle_step") + ": gas step " + steps +
                     " gives an acoustic Courant number (c_T + |u|) dt / d_min = " + formatted("%.3g", courant) +
                     " > " + formatted("%.2g", fluid::c_maxAcousticCourant) + " (c_T = " + formatted("%.1f", c) +
                     " m/s, d_min = " + formatted("%.3g", dMin * 1e3) +
                     " mm; docs/physics.md 6.3, hazard 16): use a smaller gas step");
  // Drag stiffness at the densest voidage the drag law sees (hazard 17), at the inlet velocity.
  const double d = scene.getDouble("particles.diameter_m");
  const double rho = g.gas.initialDensity_kg_m3();
  const double eps = dragVoidageMin_;
  fluid::DragInput in{d, eps, eps * uMax, rho, viscosity_pa_s_};
  const double beta = fluid::momentumExchange_kg_m3_s(law_->coefficient, in);
  // The gas's drag is explicit over each gas step: the held force's linear response to the gas
  // velocity (DragExchange) follows it from step to step however long the coupling
  // interval. (Without that response a force held over the interval would make the relaxation
  // explicit over the whole interval, and the gas unstable in a dense bed beyond this bound.)
  const double relaxation = g.timeStep_s * beta / (eps * rho);
  if (relaxation > c_maxDragRelaxation)
    throw InputError(scene.where("fluid.steps_per_particle_step") + ": gas step " + formatted("%.3g", g.timeStep_s) +
                     " s gives dt beta / (eps rho_g) = " + formatted("%.3g", relaxation) + " > 0.54 at eps = " +
                     formatted("%.2f", eps) + " (docs/physics.md 6.3, hazard 17): the dense-bed cells would diverge");
}

void FluidCoupling::applyVoidage(int stepsSinceRefresh) {
  // Interval 1: the current voidage. Longer intervals: linear in time from the previous refresh's
  // voidage to this one's, reached at the next refresh, so the gas sees a continuous eps(t) (a jump
  // would be a pressure jump, hazard 19) one interval late.
  if (refreshInterval_ == 1) {
    gas_->setVoidage(epsNext_);
  } else {
    const double f = static_cast<double>(stepsSinceRefresh) / refreshInterval_;
    for (std::size_t c = 0; c < epsRamp_.size(); ++c)
      epsRamp_[c] = epsPrevious_[c] + f * (epsNext_[c] - epsPrevious_[c]);
    gas_->setVoidage(epsRamp_);
  }
  // The fields the particles see (face-flux velocity, pressure gradient) are read at refreshes
  // only; between them the gas step updates its own primitives.
  if (stepsSinceRefresh == 0) gas_->updateFields();
}

void FluidCoupling::spreadDrag(bool withFactor) {
  // S_p,c V_c = sum_i w_ic F_d,i with the weights that gave the voidage and the interpolation, so
  // that sum_c = sum_i to round-off (hazard 12); held, with the particles' forces, to the next
  // refresh. With the drag's response (withFactor), K_c = sum_i w_ic k_i in the same pass.
  auto& [cellFx, cellFy, cellFz] = exchange_.heldForce();
  const std::size_t n = dragForce_.size(), cells = cellFx.size();
  const auto& d = dragForce_;
  std::array<double, 3> particleSum{};
  if (withFactor) {
    const std::array<double, 4> sum = fluid::spreadInBlocks<4>(
        voidage_, cells,
        [&](std::size_t i) {
          return std::array<double, 4>{d.x[i], d.y[i], d.z[i], dragFactor_[i]};
        },
        {cellFx.data(), cellFy.data(), cellFz.data(), cellFactor_.data()}, spreadScratch_);
    particleSum = {sum[0], sum[1], sum[2]};
  } else {
    particleSum = fluid::spreadInBlocks<3>(
        voidage_, cells,
        [&](std::size_t i) {
          return std::array<double, 3>{d.x[i], d.y[i], d.z[i]};
        },
        {cellFx.data(), cellFy.data(), cellFz.data()}, spreadScratch_);
  }
  double cellSumX = 0.0, cellSumY = 0.0, cellSumZ = 0.0, pressureSum = 0.0;
  for (std::size_t c = 0; c < cells; ++c) cellSumX += cellFx[c], cellSumY += cellFy[c], cellSumZ += cellFz[c];
  for (std::size_t i = 0; i < n; ++i) pressureSum += pressureForce_.z[i];
  diag_.dragForceZ_N = particleSum[2];
  diag_.pressureForceZ_N = pressureSum;
  diag_.momentumExchangeResidual_N = std::max(
      {std::abs(cellSumZ - particleSum[2]), std::abs(cellSumX - particleSum[0]), std::abs(cellSumY - particleSum[1])});
}

void FluidCoupling::returnResponseImpulse(std::size_t n) {
  // What the gas's drag response gave over the last interval, J_c, goes to the particles of each
  // cell now in proportion to their drag factors, as a force held over this interval:
  // C_i = k_i sum_c w_ic J_c / (K_c T), so that sum_i C_i T = sum_c J_c over the cells with K_c > 0
  // (the others keep theirs until particles arrive, DragExchange::startResponse).
  const auto& J = exchange_.responseImpulse();
  const bool anyImpulse = !J[0].empty();  // (none before the first response)
  const double interval_s = refreshInterval_ * particleTimeStep_s_;
  const std::size_t cells = cellFactor_.size();
  double returnedZ = 0.0;
  for (std::size_t c = 0; c < cells; ++c) {
    const double k = cellFactor_[c];
    const double scale = k > 0.0 && anyImpulse ? 1.0 / (k * interval_s) : 0.0;
    for (int q = 0; q < 3; ++q) cellReturn_[3 * c + q] = scale > 0.0 ? J[q][c] * scale : 0.0;
    if (scale > 0.0) returnedZ += J[2][c];
  }
  correctionForce_.resize(n);
  const fluid::CellWeight* weights = voidage_.allWeights().data();
#pragma omp parallel for schedule(static) if (n >= dem::c_minParallelParticles)
  for (std::size_t i = 0; i < n; ++i) {
    double cx = 0.0, cy = 0.0, cz = 0.0;
    for (std::size_t e = voidage_.firstWeight(i); e < voidage_.firstWeight(i + 1); ++e) {
      const double* r = cellReturn_.data() + 3 * weights[e].cell;
      cx += weights[e].weight * r[0], cy += weights[e].weight * r[1], cz += weights[e].weight * r[2];
    }
    const double k = dragFactor_[i];
    correctionForce_.x[i] = k * cx, correctionForce_.y[i] = k * cy, correctionForce_.z[i] = k * cz;
    heldForce_.x[i] += correctionForce_.x[i];
    heldForce_.y[i] += correctionForce_.y[i];
    heldForce_.z[i] += correctionForce_.z[i];
  }
  diag_.returnedImpulseZ_Ns = returnedZ;
  gas_->updatePrimitivesIfStale();  // u_c,0: the velocity of this state
  exchange_.startResponse(cellFactor_, *gas_);
}

void FluidCoupling::refresh(const dem::ParticleState& s) {
  auto t0 = Clock::now();
  const std::vector<double> eps = refreshVoidage(s);
  timings_.voidage_s += since(t0);
  t0 = Clock::now();
  interpolateDrag(s, eps);
  timings_.interpolateDrag_s += since(t0);
}

std::vector<double> FluidCoupling::refreshVoidage(const dem::ParticleState& s) {
  voidage_.update({s.position.x, s.position.y, s.position.z, s.radius});
  refreshPosition_ = s.position;  // so that a restart can rebuild these weights exactly
  diag_.voidage = voidage_.stats(dragVoidageMin_);
  std::vector<double> eps = voidage_.voidages();
  for (std::size_t c = 0; c < eps.size(); ++c) {
    if (!(eps[c] >= voidageErrorBelow_)) {
      const fluid::CellIndex ci = grid_->cellIndex(c);
      throw InstabilityError("gas cell (annulus " + std::to_string(ci.annulus) + ", sector " +
                             std::to_string(ci.sector) + ", layer " + std::to_string(ci.layer) + ") has voidage " +
                             formatted("%.4g", eps[c]) + " < fluid.voidage_error_below = " +
                             formatted("%.3g", voidageErrorBelow_) + " at step " + std::to_string(s.step) +
                             ": particles overlap far more than a packing allows (contact time step or stiffness?)");
    }
    eps[c] = std::min(eps[c], 1.0);  // > 1 only by rounding (docs/physics.md 7.4)
  }
  if (epsNext_.empty()) {
    epsPrevious_ = eps;
    epsNext_ = eps;
    if (diag_.gasSteps == 0) gas_->setVoidageAtConstantPressure(eps);  // t = 0: the bed starts in the gas at rest
  } else if (refreshInterval_ == 1) {
    epsPrevious_ = eps;
    epsNext_ = eps;
  } else {
    epsPrevious_.swap(epsNext_);
    epsNext_ = eps;
  }
  applyVoidage(0);
  return eps;
}

void FluidCoupling::interpolateDrag(const dem::ParticleState& s, const std::vector<double>& eps) {
  const std::size_t n = s.size();
  dragForce_.resize(n);
  pressureForce_.resize(n);
  heldForce_.resize(n);
  const bool respond = dragResponds();
  if (respond) dragFactor_.resize(n);
  const auto ux = gas_->reconstructedVelocityX(), uy = gas_->reconstructedVelocityY(),
             uz = gas_->reconstructedVelocityZ();
  const auto gx = gas_->pressureGradientX(), gy = gas_->pressureGradientY(), gz = gas_->pressureGradientZ();
  // The cell fields the particles read, one 64-byte row per cell (one cache line per weight
  // instead of eight), the density divided out once per cell rather than once per weight.
  const std::size_t cells = eps.size();
  cellFields_.resize(c_cellFieldCount * cells);
  for (std::size_t c = 0; c < cells; ++c) {
    double* f = cellFields_.data() + c_cellFieldCount * c;
    f[0] = eps[c], f[1] = ux[c], f[2] = uy[c], f[3] = uz[c];
    f[4] = gx[c], f[5] = gy[c], f[6] = gz[c], f[7] = gas_->density(c);
  }
  const double* fields = cellFields_.data();
  std::uint64_t clips = 0;
  const fluid::DragCoefficientFn law = law_->coefficient;
  const double mu = viscosity_pa_s_, epsMin = dragVoidageMin_;
  // Per chunk of particles: one loop over the chunk's weights into per-particle sums (each weight
  // knows its particle; the sums run in the same order as a loop per particle, without its
  // mispredicted exits), then the drag per particle.
  constexpr std::size_t chunk = 256;  // particles: the sums are 16 KiB
  const fluid::CellWeight* weights = voidage_.allWeights().data();
#pragma omp parallel for schedule(static) reduction(+ : clips) if (n >= dem::c_minParallelParticles)
  for (std::size_t c0 = 0; c0 < n; c0 += chunk) {
    const std::size_t c1 = std::min(n, c0 + chunk);
    double sums[chunk][c_cellFieldCount] = {};  // eps, u (3), grad p (3), rho_g at each particle
    for (std::size_t k = voidage_.firstWeight(c0); k < voidage_.firstWeight(c1); ++k) {
      const fluid::CellWeight& w = weights[k];
      const double* f = fields + c_cellFieldCount * w.cell;
      double* q = sums[w.particle - c0];
      for (std::size_t m = 0; m < c_cellFieldCount; ++m) q[m] += w.weight * f[m];
    }
    for (std::size_t i = c0; i < c1; ++i) {
      const double* q = sums[i - c0];
      const double e = q[0], vx = q[1], vy = q[2], vz = q[3], px = q[4], py = q[5], pz = q[6], rho = q[7];
      // F_gradp = -V_i (grad p)_i (docs/physics.md 5.6).
      const double volume = voidage_.particleVolume_m3(i);
      const double fpx = -volume * px, fpy = -volume * py, fpz = -volume * pz;
      const double dx = vx - s.velocity.x[i], dy = vy - s.velocity.y[i], dz = vz - s.velocity.z[i];
      const double slip = std::sqrt(dx * dx + dy * dy + dz * dz);
      double eDrag = std::min(e, 1.0);
      if (eDrag < epsMin) {
        eDrag = epsMin;
        ++clips;
      }
      // docs/physics.md 5.6: Re_i = eps_i rho_g |u_i - v_i| d / mu, k_i = 3 pi mu d eps_i F.
      const fluid::DragInput in{2.0 * s.radius[i], eDrag, eDrag * slip, rho, mu};
      const double k = fluid::dragFactor_kg_s(law, in);
      // F_d = k_i (u_i - v_i) (docs/physics.md 5.6), and the particle's whole fluid force.
      const double fdx = k * dx, fdy = k * dy, fdz = k * dz;
      if (respond) dragFactor_[i] = k;
      dragForce_.x[i] = fdx, dragForce_.y[i] = fdy, dragForce_.z[i] = fdz;
      pressureForce_.x[i] = fpx, pressureForce_.y[i] = fpy, pressureForce_.z[i] = fpz;
      heldForce_.x[i] = fdx + fpx, heldForce_.y[i] = fdy + fpy, heldForce_.z[i] = fdz + fpz;
    }
  }
  diag_.dragVoidageClips += clips;
  spreadDrag(respond);
  if (respond) returnResponseImpulse(n);
}

dem::ParticleForces FluidCoupling::forces(const dem::ParticleState& s) {
  const bool gasStep = calls_ % static_cast<std::uint64_t>(stepsPerGasStep_) == 0;
  const auto sinceRefresh = static_cast<int>(calls_ % static_cast<std::uint64_t>(refreshInterval_));
  if (weightsFromCheckpoint_ && sinceRefresh != 0) {
    // Restarted inside a coupling interval: the weights of the last refresh, from its positions,
    // and the gas's share of the held drag with them.
    voidage_.update({refreshPosition_.x, refreshPosition_.y, refreshPosition_.z, s.radius});
    diag_.voidage = voidage_.stats(dragVoidageMin_);
    spreadDrag(false);  // (the response's K_c, u_c,0 and impulse come with the gas state)
  }
  weightsFromCheckpoint_ = false;
  if (sinceRefresh == 0 || heldForce_.size() != s.size())
    refresh(s);
  else if (gasStep)
    applyVoidage(sinceRefresh);
  ++calls_;
  if (!gasStep) return heldForce();
  const auto t0 = Clock::now();
  gas_->updatePrimitivesIfStale();            // (the velocity the drag's response reads)
  gas_->step(exchange_.forceForStep(*gas_));  // the held source S_p,c (spreadDrag), with its response
  fluid::checkAcousticCourant(*gas_, *grid_, s.time_s);
  timings_.gas_s += since(t0);
  ++diag_.gasSteps;
  const fluid::GasDiagnostics& g = gas_->diagnostics();
  const fluid::GasConfig& gc = gas_->config();
  diag_.bedPressureDrop_pa =
      g.bottomPressure_pa - g.topPressure_pa - gc.gas.initialDensity_kg_m3() * gc.gravity_m_s2 * grid_->height_m();
  return heldForce();
}

}  // namespace fbmr::coupling
