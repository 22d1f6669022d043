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
inline constexpr ChoiceTable<Integrator, 2> c_integratorNames{{{"ab3", Integrator::ab3},
                                                               {"velocity_verlet", Integrator::velocityVerlet}}};

// Material and law parameters of one contact type (particle-particle or particle-wall).
struct ContactMaterial {
  double youngs_pa = 1.2e8;
  double poisson = 0.33;
  double friction = 0.1;
  double alphaN = 0.02;   // Tsuji normal damping (docs/physics.md 2.3)
  double alphaT = 1e-4;   // Tsuji tangential damping
};

struct DemConfig {
  ContactMaterial particle;           // [contact]
  ContactMaterial wall;               // [walls] (damping as [contact])
  bool contacts = true;               // [contact] present
  double timeStep_s = 1.25e-6;
  Integrator integrator = Integrator::ab3;
  double gravity_m_s2 = 0.0;          // along -z; 0 without [gravity]
  double bedRadius_m = 0.022;
  double domainHeight_m = 0.12;
  bool lid = true;
  double skin_m = 1.2e-4;
  std::uint64_t sortInterval_steps = 1000;  // rows re-sorted by position every this many steps (0: never)
  double maxOverlapFraction = 0.05;
  double density_kg_m3 = 900.0;

  static DemConfig fromScene(const Scene& scene);
  // Restitution implied by alpha_n (docs/physics.md 2.2 table, interpolated), for the log.
  double impliedRestitution() const;
};

}  // namespace fbmr::dem
