#include "simulate/dem/dem_config.h"

#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "common/scene.h"

namespace fbmr::dem {

DemConfig DemConfig::fromScene(const Scene& scene) {
  DemConfig c;
  c.contacts = scene.hasTable("contact");
  c.particle.youngs_pa = scene.getDouble("contact.youngs_modulus_pa");
  c.particle.poisson = scene.getDouble("contact.poisson_ratio");
  c.particle.friction = scene.getDouble("contact.friction");
  c.particle.alphaN = scene.getDouble("contact.normal_damping");
  c.particle.alphaT = scene.getDouble("contact.tangential_damping");
  c.wall = c.particle;
  c.wall.youngs_pa = scene.getDouble("walls.youngs_modulus_pa");
  c.wall.poisson = scene.getDouble("walls.poisson_ratio");
  c.wall.friction = scene.getDouble("walls.friction");
  c.lid = scene.getBool("walls.lid");
  c.timeStep_s = scene.getDouble("integration.time_step_s");
  c.integrator = scene.getChoice("integration.scheme", c_integratorNames);
  c.gravity_m_s2 = scene.hasTable("gravity") ? scene.getDouble("gravity.acceleration_m_s2") : 0.0;
  c.bedRadius_m = 0.5 * scene.getDouble("bed.diameter_m");
  c.domainHeight_m = scene.getDouble("bed.height_m");
  c.skin_m = scene.getDouble("contact.neighbour_skin_m");
  c.sortInterval_steps = static_cast<std::uint64_t>(scene.getInt("contact.sort_interval_steps"));
  c.maxOverlapFraction = scene.getDouble("contact.max_overlap_fraction");
  c.density_kg_m3 = scene.getDouble("particles.density_kg_m3");
  const double d = scene.getDouble("particles.diameter_m");
  if (c.skin_m > d)
    throw InputError(scene.where("contact.neighbour_skin_m") + ": a skin larger than the particle diameter (" +
                     std::to_string(d) + " m) only slows the neighbour search");
  return c;
}

double DemConfig::impliedRestitution() const {
  // docs/physics.md 2.2: e(alpha) for the Tsuji dashpot (speed-independent), RK4 at dt = t_c/5000.
  static const double alpha[] = {0, 0.01, 0.02, 0.04, 0.05, 0.075, 0.1, 0.2, 0.3, 0.5};
  static const double e[] = {1.000, 0.986, 0.972, 0.945, 0.932, 0.900, 0.869, 0.754, 0.654, 0.486};
  const double a = particle.alphaN;
  if (a >= 0.5) return NAN;
  for (int k = 0; k < 9; ++k)
    if (a <= alpha[k + 1]) return e[k] + (e[k + 1] - e[k]) * (a - alpha[k]) / (alpha[k + 1] - alpha[k]);
  return NAN;
}

}  // namespace fbmr::dem
