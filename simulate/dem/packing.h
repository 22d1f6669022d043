// `simulate --pack`: insert a scene's particles without overlap in the tube and settle them under
// gravity into a bed at rest.
//
// Insertion: a square lattice of pitch packing.lattice_spacing x the largest diameter inside
// r <= R - r_max, layer after layer from the plate, each site offset at random by up to
// packing.jitter x d (no two spheres overlap). Settling: soft, strongly damped contacts
// (packing.youngs_modulus_pa, packing.normal_damping for the normal and tangential dashpots)
// allow a large step until the rms speed is below packing.rest_velocity_m_s; the stiffness is then raised by 10^(1/8)
// per 1 ms stage (the overlaps relax quasi-statically); a drag -c m v (packing.viscous_damping_1_s) helps all settling
// stages come to rest, since nothing else stops a sphere rolling on the surface; up to the scene's modulus, held until
// at rest again; the scene's own contact law then runs for packing.relax_duration_s. The bed height is where the solid
// fraction of 1 mm slabs falls below half its value in the body of the bed.
#pragma once

#include <functional>
#include <string>

#include "simulate/dem/dem_config.h"
#include "simulate/dem/particle_state.h"

namespace fbmr {
class Scene;
}

namespace fbmr::dem {

struct PackingConfig {
  double latticeSpacing = 1.08, jitter = 0.02;
  double softYoungs_pa = 1.2e5, dampingAlpha = 0.5, softTimeStep_s = 1.6e-5;
  double maxDuration_s = 1.5, restVelocity_m_s = 1e-3, relaxDuration_s = 2e-3;
  double viscousDamping_1_s = 20.0;  // F = -c m v while settling, never in the final relaxation
  double gravity_m_s2 = 9.81;
  std::uint64_t seed = 1;
  static PackingConfig fromScene(const Scene& scene);
};

// Lattice insertion; InputError if the particles do not fit below bed.height_m.
ParticleState insertParticles(const std::vector<double>& radii, double density_kg_m3, double bedRadius_m,
                              double domainHeight_m, const PackingConfig& config);

struct BedMeasure {
  double height_m = 0.0;
  double packingFraction = 0.0;  // N V_p / (pi R^2 H)
};
BedMeasure measureBed(const ParticleState& s, double bedRadius_m);

struct PackingReport {
  double settleTime_s = 0.0;
  std::uint64_t steps = 0;
  double finalRmsSpeed_m_s = 0.0;
  BedMeasure bed;
};

// Settles `state` in place. progress(simulated s, max speed m/s) is called now and then.
PackingReport settleBed(ParticleState& state, const DemConfig& real, const PackingConfig& config,
                        const std::function<void(double, double)>& progress);

}  // namespace fbmr::dem
