#include "simulate/dem/packing.h"

#include <algorithm>
#include <cmath>

#include "common/constants.h"
#include "common/errors.h"
#include "common/rng.h"
#include "common/scene.h"
#include "common/sphere_volume.h"
#include "simulate/dem/contact_time_step.h"
#include "simulate/dem/dem_system.h"
#include "simulate/dem/external_force.h"

namespace fbmr::dem {

PackingConfig PackingConfig::fromScene(const Scene& scene) {
  PackingConfig c;
  c.latticeSpacing = scene.getDouble("packing.lattice_spacing");
  c.jitter = scene.getDouble("packing.jitter");
  c.softYoungs_pa = scene.getDouble("packing.youngs_modulus_pa");
  c.dampingAlpha = scene.getDouble("packing.normal_damping");
  c.softTimeStep_s = scene.getDouble("packing.time_step_s");
  c.maxDuration_s = scene.getDouble("packing.max_duration_s");
  c.restVelocity_m_s = scene.getDouble("packing.rest_velocity_m_s");
  c.relaxDuration_s = scene.getDouble("packing.relax_duration_s");
  c.viscousDamping_1_s = scene.getDouble("packing.viscous_damping_1_s");
  c.gravity_m_s2 = scene.getDouble("gravity.acceleration_m_s2");
  c.seed = static_cast<std::uint64_t>(scene.getInt("particles.seed"));
  if (2.0 * c.jitter >= c.latticeSpacing - 1.0)
    throw InputError(scene.where("packing.jitter") + ": must be below (lattice_spacing - 1) / 2 = " +
                     std::to_string((c.latticeSpacing - 1.0) / 2) + " so that inserted spheres cannot overlap");
  return c;
}

ParticleState insertParticles(const std::vector<double>& radii, double density, double R, double H,
                              const PackingConfig& c) {
  const double rMax = *std::max_element(radii.begin(), radii.end());
  const double pitch = c.latticeSpacing * 2.0 * rMax, jitter = c.jitter * 2.0 * rMax;
  const double reach = R - rMax - jitter;  // centres stay this close to the axis
  // Lattice sites of one layer, inside the disk, centred on the axis.
  std::vector<std::pair<double, double>> sites;
  const int half = static_cast<int>(reach / pitch) + 1;
  for (int a = -half; a <= half; ++a)
    for (int b = -half; b <= half; ++b) {
      const double x = (a + 0.5) * pitch, y = (b + 0.5) * pitch;
      if (x * x + y * y <= reach * reach) sites.emplace_back(x, y);
    }
  const std::size_t n = radii.size();
  if (sites.empty())
    throw InputError("cannot insert particles: no lattice site of pitch packing.lattice_spacing x d = " +
                     std::to_string(pitch) + " m fits in the tube (bed.diameter_m / 2 = " + std::to_string(R) +
                     " m) with particles.diameter_m / 2 = " + std::to_string(rMax) + " m (+ packing.jitter x d)");
  const std::size_t layers = (n + sites.size() - 1) / sites.size();
  const double top = rMax + jitter + (layers - 1) * pitch + rMax + jitter;
  if (top > H)
    throw InputError("cannot insert " + std::to_string(n) + " particles: " + std::to_string(layers) + " layers of " +
                     std::to_string(sites.size()) + " reach z = " + std::to_string(top) +
                     " m, above bed.height_m = " + std::to_string(H) + " (lower packing.lattice_spacing?)");
  ParticleState s;
  s.initialise(radii, density);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& [x, y] = sites[i % sites.size()];
    const double z = rMax + jitter + static_cast<double>(i / sites.size()) * pitch;
    auto offset = [&](RngStream st) { return jitter * (2.0 * uniform01(c.seed, st, i) - 1.0); };
    s.position.x[i] = x + offset(RngStream::initialPositionX);
    s.position.y[i] = y + offset(RngStream::initialPositionY);
    s.position.z[i] = z + offset(RngStream::initialPositionZ);
  }
  return s;
}

BedMeasure measureBed(const ParticleState& s, double R) {
  constexpr double slab = 1e-3;
  double zTop = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) zTop = std::max(zTop, s.position.z[i] + s.radius[i]);
  const std::size_t slabs = static_cast<std::size_t>(zTop / slab) + 1;
  std::vector<double> solid(slabs, 0.0);
  double volume = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v = sphereVolume(s.radius[i]);
    volume += v;
    solid[std::min(slabs - 1, static_cast<std::size_t>(std::max(0.0, s.position.z[i]) / slab))] += v;
  }
  const double slabVolume = c_pi * R * R * slab;
  // Body of the bed: slabs between 25 % and 50 % of the top (away from the plate and the surface).
  double body = 0.0;
  std::size_t count = 0;
  for (std::size_t k = slabs / 4; k < std::max(slabs / 2, slabs / 4 + 1); ++k, ++count) body += solid[k] / slabVolume;
  body /= std::max<std::size_t>(count, 1);
  BedMeasure m;
  m.height_m = zTop;
  for (std::size_t k = slabs / 4; k < slabs; ++k)
    if (solid[k] / slabVolume < 0.5 * body) {
      m.height_m = k * slab;
      break;
    }
  m.packingFraction = volume / (c_pi * R * R * m.height_m);
  return m;
}

namespace {
// Settling drag F = -c m v (packing only).
class ViscousDamping final : public ExternalForce {
 public:
  explicit ViscousDamping(double c_1_s) : c_(c_1_s) {}
  bool rowsMayBeReordered() const override { return true; }  // (rebuilt from the state each call)
  ParticleForces forces(const ParticleState& s) override {
    f_.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double k = c_ * s.mass[i];
      f_.x[i] = -k * s.velocity.x[i];
      f_.y[i] = -k * s.velocity.y[i];
      f_.z[i] = -k * s.velocity.z[i];
    }
    return {f_.x, f_.y, f_.z};
  }

 private:
  double c_;
  Vec3Array f_;
};

// Root-mean-square particle speed (m/s): the settling criterion.
double rmsSpeed(const ParticleState& s) {
  double v2 = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    v2 += s.velocity.x[i] * s.velocity.x[i] + s.velocity.y[i] * s.velocity.y[i] + s.velocity.z[i] * s.velocity.z[i];
  return std::sqrt(v2 / static_cast<double>(s.size()));
}

// A time step resolving the stiffest contact of a stage: 1/25 of the smallest pair's contact time
// at the check speed.
double stepFor(const DemConfig& c, const ParticleState& s) {
  const double r = *std::min_element(s.radius.begin(), s.radius.end());
  const double m = sphereVolume(r) * c.density_kg_m3;
  return pairContactTime_s(c, r, m, c_checkImpactSpeed_m_s) / 25.0;
}
}  // namespace

PackingReport settleBed(ParticleState& state, const DemConfig& real, const PackingConfig& pc,
                        const std::function<void(double, double)>& progress) {
  PackingReport report;
  DemConfig finalConfig = real;
  finalConfig.gravity_m_s2 = pc.gravity_m_s2;
  DemConfig soft = real;
  soft.contacts = true;
  soft.gravity_m_s2 = pc.gravity_m_s2;
  soft.particle.youngs_pa = soft.wall.youngs_pa = pc.softYoungs_pa;
  soft.particle.alphaN = soft.wall.alphaN = pc.dampingAlpha;
  soft.particle.alphaT = soft.wall.alphaT = pc.dampingAlpha;  // damp the tangential springs too
  soft.timeStep_s = std::min(pc.softTimeStep_s, stepFor(soft, state));
  soft.maxOverlapFraction = 0.2;
  double t = 0.0;
  ViscousDamping drag(pc.viscousDamping_1_s);
  auto runStage = [&](const DemConfig& c, double minDuration, double maxDuration, bool untilRest) {
    state.historyDepth = 0;  // a new step size: restart the AB3 history
    DemSystem sys(c, std::move(state));
    if (untilRest || &c != &finalConfig) sys.addExternalForce(&drag);
    const std::uint64_t check = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(1e-3 / c.timeStep_s));
    double elapsed = 0.0, speed = 0.0;
    for (std::uint64_t k = 1;; ++k) {
      sys.step();
      ++report.steps;
      elapsed += c.timeStep_s;
      if (k % check != 0) continue;
      speed = rmsSpeed(sys.state());
      progress(t + elapsed, speed);
      if (elapsed >= minDuration && (!untilRest || speed < pc.restVelocity_m_s)) break;
      if (elapsed >= maxDuration) {
        if (untilRest)
          throw InstabilityError("packing did not come to rest within packing.max_duration_s = " +
                                 std::to_string(pc.maxDuration_s) + " s (rms speed " + std::to_string(speed) +
                                 " m/s, packing.rest_velocity_m_s = " + std::to_string(pc.restVelocity_m_s) + ")");
        break;
      }
    }
    t += elapsed;
    state = sys.state();
    report.finalRmsSpeed_m_s = speed;
  };
  // 1. Fall and settle with soft, damped contacts.
  runStage(soft, 0.05, pc.maxDuration_s, true);
  // 2. Stiffen gradually, eight steps per decade of modulus, 1 ms each: a tenfold jump released
  //    the settled overlaps of a 30 mm soft bed as a 0.3 m/s burst; 1.33x steps stay quasi-static.
  DemConfig stage = soft;
  const double factor = std::pow(10.0, 1.0 / 8.0);
  while (stage.particle.youngs_pa < real.particle.youngs_pa) {
    stage.particle.youngs_pa = std::min(factor * stage.particle.youngs_pa, real.particle.youngs_pa);
    stage.wall.youngs_pa = std::min(factor * stage.wall.youngs_pa, real.wall.youngs_pa);
    stage.timeStep_s = std::min(soft.timeStep_s, stepFor(stage, state));
    const bool last = stage.particle.youngs_pa >= real.particle.youngs_pa;
    runStage(stage, 1e-3, last ? pc.maxDuration_s : 1e-3, last);  // the real stiffness: until at rest
  }
  // 3. The scene's own law and step, without the settling drag.
  runStage(finalConfig, pc.relaxDuration_s, pc.relaxDuration_s, false);
  state.velocity.resize(state.size());  // at rest by construction: start the run from zero
  state.angularVelocity.resize(state.size());
  for (auto* a : {&state.accel1, &state.accel2, &state.vel1, &state.vel2, &state.alpha1, &state.alpha2})
    a->resize(state.size());
  state.historyDepth = 0;
  state.step = 0;
  state.time_s = 0.0;
  report.settleTime_s = t;
  report.bed = measureBed(state, real.bedRadius_m);
  return report;
}

}  // namespace fbmr::dem
