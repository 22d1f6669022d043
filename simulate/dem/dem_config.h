// Everything the DEM needs from a scene, validated once (docs/style.md practice 5).
#pragma once

#include <cstdint>
#include <string>

#include "common/choice.h"

namespace fbmr {
class Scene;
}

namespace fbmr::dem {

enum class Integrator { ab3, velocityVerlet };
// The names of integration.scheme.
inline constexpr ChoiceTable<Integrator, 2> c_integratorNames{
    {{"ab3", Integrator::ab3}, {"velocity_verlet", Integrator::velocityVerlet}}};

// Which contact law (contact.model): its position in the registry's list (contact/contact_laws.h);
// 0 is hertz_tsuji.
struct ContactLawId {
  std::uint8_t index = 0;
};

// Material and law parameters of one contact type (particle-particle or particle-wall).
struct ContactMaterial {
  ContactLawId law;
  double youngs_pa = 1.2e8;
  double poisson = 0.33;
  double friction = 0.1;
  // Dimensionless dashpots, eta = alpha sqrt(m* k) (times delta^{1/4} for Hertz-Tsuji; docs/physics.md
  // 2.3, 2.6): the linear law's alphaN is 2 zeta, set from contact.restitution.
  double alphaN = 0.02;
  double alphaT = 1e-4;
  // Linear law: the impact speed at which its spring gives Hertz's peak overlap (docs/physics.md 2.6).
  double characteristicVelocity_m_s = 0.5;
};

struct DemConfig {
  ContactMaterial particle;  // [contact]
  ContactMaterial wall;      // [walls] (damping as [contact])
  bool contacts = true;      // [contact] present
  double timeStep_s = 1.25e-6;
  Integrator integrator = Integrator::ab3;
  double gravity_m_s2 = 0.0;  // along -z; 0 without [gravity]
  double bedRadius_m = 0.022;
  double domainHeight_m = 0.12;
  bool lid = true;
  double skin_m = 1.2e-4;
  std::uint64_t sortInterval_steps = 1000;  // rows re-sorted by position every this many steps (0: never)
  double maxOverlapFraction = 0.05;
  double density_kg_m3 = 900.0;

  static DemConfig fromScene(const Scene& scene);
};

}  // namespace fbmr::dem
