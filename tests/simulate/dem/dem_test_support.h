// Small builders for DEM tests: a few particles, the paper's material, no scene file needed.
#pragma once

#include <utility>
#include <vector>

#include "simulate/dem/dem_config.h"
#include "simulate/dem/dem_system.h"
#include "simulate/dem/external_force.h"

namespace fbmr::dem::testing {

struct P {
  double x, y, z, vx, vy, vz;
  double wx = 0, wy = 0, wz = 0;
  double r = 0.6e-3;
};

inline DemConfig paperConfig(double dt = 1.25e-6, double alphaN = 0.02, bool gravity = false) {
  DemConfig c;
  c.timeStep_s = dt;
  c.particle.alphaN = alphaN;
  c.wall.alphaN = alphaN;
  c.gravity_m_s2 = gravity ? 9.81 : 0.0;
  c.lid = false;
  return c;
}

inline ParticleState makeState(const std::vector<P>& ps, double density = 900.0) {
  ParticleState s;
  std::vector<double> radii;
  for (const auto& p : ps) radii.push_back(p.r);
  s.initialise(radii, density);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    s.position.x[i] = ps[i].x;
    s.position.y[i] = ps[i].y;
    s.position.z[i] = ps[i].z;
    s.velocity.x[i] = ps[i].vx;
    s.velocity.y[i] = ps[i].vy;
    s.velocity.z[i] = ps[i].vz;
    s.angularVelocity.x[i] = ps[i].wx;
    s.angularVelocity.y[i] = ps[i].wy;
    s.angularVelocity.z[i] = ps[i].wz;
  }
  return s;
}

// A force held per particle (as the gas coupling holds its forces between refreshes).
class HeldForce final : public ExternalForce {
 public:
  HeldForce(std::vector<double> fx, std::vector<double> fz)
      : fx_(std::move(fx)), fy_(fx_.size(), 0.0), fz_(std::move(fz)) {}
  ParticleForces forces(const ParticleState&) override { return {fx_, fy_, fz_}; }
  bool rowsMayBeReordered() const override { return true; }

 private:
  std::vector<double> fx_, fy_, fz_;
};

}  // namespace fbmr::dem::testing
