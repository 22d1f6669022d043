#include "simulate/dem/dem_config.h"

#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "common/scene.h"
#include "simulate/dem/contact/contact_laws.h"

namespace fbmr::dem {

DemConfig DemConfig::fromScene(const Scene& scene) {
  DemConfig c;
  c.contacts = scene.hasTable("contact");
  c.particle.youngs_pa = scene.getDouble("contact.youngs_modulus_pa");
  c.particle.poisson = scene.getDouble("contact.poisson_ratio");
  c.particle.friction = scene.getDouble("contact.friction");
  c.particle.alphaT = scene.getDouble("contact.tangential_damping");
  readContactLaw(scene, c.particle);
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

}  // namespace fbmr::dem
