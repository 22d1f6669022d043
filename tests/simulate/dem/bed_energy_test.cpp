// Energy over many sticking cycles (docs/physics.md 2.4, 6.3; label long): 2,000 of the paper's
// particles dropped from the insertion lattice into a 17.6 mm tube settle into a dense bed under
// gravity with the paper's law and step, no gas, for 0.2 s. The total energy
//   E = kinetic (translation + rotation) + m g z + sum over contacts of the normal spring's
//       (2/5) k_n delta^{5/2} and the tangential spring's (1/2) k_t |delta_t|^2
// may only fall (dashpots, sliding, AB3's own damping): a contact law or an integrator that feeds
// energy into the sticking contacts (a Mindlin k_t that changes with delta while a spring is held,
// a spring that grows, an unstable step) would show as E rising above its running minimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "simulate/dem/contact/hertz_tsuji.h"
#include "simulate/dem/packing.h"
#include "tests/simulate/dem/dem_test_support.h"

namespace fbmr::dem {
namespace {

struct EnergyParts {
  double kinetic_j = 0, gravity_j = 0, normalSpring_j = 0, tangentialSpring_j = 0;
  double total() const { return kinetic_j + gravity_j + normalSpring_j + tangentialSpring_j; }
};

// The spring energies of one contact with overlap delta and spring s: (2/5) k_n delta^{5/2} and
// (1/2) k_t' sqrt(delta) |s|^2 (docs/physics.md 2.2, 2.4).
double normalEnergy(double kn, double delta) { return 0.4 * kn * delta * delta * std::sqrt(delta); }
double tangentialEnergy(double ktPrime, double delta, double sx, double sy, double sz) {
  return 0.5 * ktPrime * std::sqrt(delta) * (sx * sx + sy * sy + sz * sz);
}

EnergyParts energy(const DemSystem& sys) {
  const ParticleState& s = sys.state();
  const DemConfig& c = sys.config();
  const double Es = contact::effectiveYoungs(1.2e8, 0.33, 1.2e8, 0.33),
               Gs = contact::effectiveShear(1.2e8, 0.33, 1.2e8, 0.33);
  EnergyParts e;
  e.kinetic_j = sys.diagnostics().kineticEnergy_j;
  for (std::size_t i = 0; i < s.size(); ++i) e.gravity_j += s.mass[i] * c.gravity_m_s2 * s.position.z[i];
  const NeighbourList& list = sys.neighbours();
  const auto& p = s.position;
  for (std::uint32_t i = 0; i + 1 < list.offsets().size(); ++i)
    for (std::uint32_t k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k) {
      const std::uint32_t j = list.partners()[k];
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      const double delta = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta <= 0) continue;
      const double Rstar = s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]);
      e.normalSpring_j += normalEnergy(contact::hertzStiffness(Es, Rstar), delta);
      e.tangentialSpring_j += tangentialEnergy(contact::mindlinStiffness(Gs, Rstar), delta, list.spring.x[k],
                                               list.spring.y[k], list.spring.z[k]);
    }
  // Walls (cylinder, plate; no lid here): m* = m, R* = R, the same material.
  const auto& ws = sys.contacts().wallSpring;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double Ri = s.radius[i], rc = std::hypot(p.x[i], p.y[i]);
    const double deltas[2] = {rc + Ri - c.bedRadius_m, Ri - p.z[i]};
    for (int w = 0; w < 2; ++w) {
      if (deltas[w] <= 0) continue;
      e.normalSpring_j += normalEnergy(contact::hertzStiffness(Es, Ri), deltas[w]);
      e.tangentialSpring_j +=
          tangentialEnergy(contact::mindlinStiffness(Gs, Ri), deltas[w], ws[w].x[i], ws[w].y[i], ws[w].z[i]);
    }
  }
  return e;
}

TEST(BedEnergy, DenseBedSettlingForTwoTenthsOfASecondNeverGainsEnergy) {
  DemConfig c = testing::paperConfig(1.25e-6, 0.02, true);
  c.bedRadius_m = 0.0088;
  c.domainHeight_m = 0.04;
  PackingConfig pc;
  pc.seed = 5;
  DemSystem sys(c, insertParticles(std::vector<double>(2000, 0.6e-3), 900.0, c.bedRadius_m, c.domainHeight_m, pc));
  const EnergyParts start = energy(sys);
  double runningMin = start.total(), worstRise = 0.0, worstRiseAt = 0.0, sticking = 0.0;
  const int steps = 160000, every = 200;  // 0.2 s
  for (int k = 1; k <= steps; ++k) {
    sys.step();
    if (k % every) continue;
    const EnergyParts e = energy(sys);
    if (e.total() - runningMin > worstRise) worstRise = e.total() - runningMin, worstRiseAt = sys.state().time_s;
    runningMin = std::min(runningMin, e.total());
    sticking = std::max(sticking, e.tangentialSpring_j);
  }
  const EnergyParts end = energy(sys);
  const double dissipated = start.total() - end.total();
  std::printf(
      "E start %.6e J (gravity %.6e), end %.6e J (kinetic %.3e, normal springs %.3e, tangential %.3e); "
      "dissipated %.4e J; largest rise above the running minimum %.3e J at t = %.4f s; contacts/particle %.2f\n",
      start.total(), start.gravity_j, end.total(), end.kinetic_j, end.normalSpring_j, end.tangentialSpring_j,
      dissipated, worstRise, worstRiseAt, sys.diagnostics().contactsPerParticle);
  EXPECT_GT(sys.diagnostics().contactsPerParticle, 4.0) << "a dense bed: many enduring contacts";
  EXPECT_GT(sticking, 0.0) << "the tangential springs were loaded";
  EXPECT_LT(end.kinetic_j, 1e-3 * dissipated) << "the bed has come to rest";
  // The bound: a rise above the running minimum stays below 1e-6 of the energy dissipated. The
  // only rise expected is the start-up's forward-Euler step in free fall, N m g^2 h^2 / 2 =
  // 1.2e-13 J here (AB2 and AB3 are exact for a constant acceleration), against ~7e-5 J dissipated.
  const double eulerStartUp = 2000 * 0.5 * sys.state().mass[0] * 9.81 * 9.81 * 1.25e-6 * 1.25e-6;
  EXPECT_LT(worstRise, std::max(1e-6 * dissipated, 2 * eulerStartUp))
      << "energy grew by " << worstRise << " J at t = " << worstRiseAt << " s";
}

}  // namespace
}  // namespace fbmr::dem
