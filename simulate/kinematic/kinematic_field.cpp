#include "simulate/kinematic/kinematic_field.h"

#include <algorithm>
#include <cmath>

#include "common/constants.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/rng.h"
#include "common/scene.h"
#include "simulate/particle_sizes.h"

namespace fbmr {

namespace {

// z = fmod(z0 + displacement, H) keeps the displacement's rounding error, |d| 2^-53: once that
// exceeds a thousandth of a particle diameter the positions are noise, and beyond ~1e308 the
// displacement overflows and z is NaN. Every field's |d| is at most |V| t (plug, gulf stream) or
// |V| T / pi (pulsed), so at most |V| max(run.duration_s, T).
void checkDisplacementResolved(const Scene& scene, const KinematicConfig& c) {
  const double duration_s = scene.getDouble("run.duration_s");
  const double largest_m = std::abs(c.velocity_m_s) * std::max(duration_s, c.period_s);
  const double resolvable_m = 1e-3 * c.diameter_m * 0x1p53;
  if (!(largest_m <= resolvable_m))
    throw InputError(scene.where("motion.velocity_m_s") + " = " + formatNumber(c.velocity_m_s) +
                     ": moves a particle up to " + formatNumber(largest_m) +
                     " m over run.duration_s = " + formatNumber(duration_s) + " s, beyond the " +
                     formatNumber(resolvable_m) + " m over which positions keep a thousandth of particles.diameter_m");
}

}  // namespace

KinematicConfig KinematicConfig::fromScene(const Scene& scene) {
  KinematicConfig c;
  c.field = scene.getChoice("motion.field", c_kinematicFieldNames);
  c.velocity_m_s = scene.getDouble("motion.velocity_m_s");
  c.period_s = scene.getDouble("motion.period_s");
  c.bedHeight_m = scene.getDouble("motion.bed_height_m");
  c.bedRadius_m = 0.5 * scene.getDouble("bed.diameter_m");
  c.count = static_cast<std::size_t>(scene.getInt("particles.count"));
  c.diameter_m = scene.getDouble("particles.diameter_m");
  c.diameterSpread = scene.getDouble("particles.diameter_spread");
  c.seed = static_cast<std::uint64_t>(scene.getInt("particles.seed"));
  if (c.bedHeight_m > scene.getDouble("bed.height_m"))
    throw InputError(scene.where("motion.bed_height_m") + " = " + std::to_string(c.bedHeight_m) +
                     ": must not exceed bed.height_m = " + std::to_string(scene.getDouble("bed.height_m")));
  if (c.diameter_m * (1.0 + 4.0 * c.diameterSpread) >= c.bedRadius_m)
    throw InputError(scene.where("particles.diameter_m") + ": particles do not fit in the tube (bed.diameter_m)");
  if (scene.isSet("particles.from_file"))
    throw InputError(scene.where("particles.from_file") + ": not used by kinematic scenes (placement is random)");
  checkDisplacementResolved(scene, c);
  return c;
}

double kinematicVelocity(KinematicFieldKind field, double V, double r, double R, double t, double T) noexcept {
  switch (field) {
    case KinematicFieldKind::plug:
      return V;
    case KinematicFieldKind::gulfStream:
      return V * (1.0 - 2.0 * r * r / (R * R));
    case KinematicFieldKind::rest:
      return 0.0;
    case KinematicFieldKind::pulsed:
      return V * std::sin(2.0 * c_pi * t / T);
  }
  return 0.0;
}

double kinematicDisplacement(KinematicFieldKind field, double V, double r, double R, double t, double T) noexcept {
  switch (field) {
    case KinematicFieldKind::plug:
      return V * t;
    case KinematicFieldKind::gulfStream:
      return V * (1.0 - 2.0 * r * r / (R * R)) * t;
    case KinematicFieldKind::rest:
      return 0.0;
    case KinematicFieldKind::pulsed:
      return V * T / (2.0 * c_pi) * (1.0 - std::cos(2.0 * c_pi * t / T));
  }
  return 0.0;
}

KinematicMotion::KinematicMotion(const KinematicConfig& c)
    : config_(c),
      x0_(c.count),
      y0_(c.count),
      z0_(c.count),
      r_(c.count),
      radius_(particleRadii(c.count, c.diameter_m, c.diameterSpread, c.seed)) {
  for (std::size_t i = 0; i < c.count; ++i) {
    // Uniform over the disk the centre can reach (r <= R - radius), uniform in z.
    const double rMax = c.bedRadius_m - radius_[i];
    const double r = rMax * std::sqrt(uniform01(c.seed, RngStream::initialPositionX, i));
    const double theta = 2.0 * c_pi * uniform01(c.seed, RngStream::initialPositionY, i);
    x0_[i] = r * std::cos(theta);
    y0_[i] = r * std::sin(theta);
    z0_[i] = c.bedHeight_m * uniform01(c.seed, RngStream::initialPositionZ, i);
    r_[i] = r;
  }
}

void KinematicMotion::evaluate(double t, std::span<double> position, std::span<double> velocity) const {
  const auto& c = config_;
  const double H = c.bedHeight_m;
  const std::size_t n = count();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double z =
        std::fmod(z0_[i] + kinematicDisplacement(c.field, c.velocity_m_s, r_[i], c.bedRadius_m, t, c.period_s), H);
    if (z < 0.0) z += H;
    if (z >= H) z -= H;  // -tiny + H rounds to H
    position[3 * i] = x0_[i];
    position[3 * i + 1] = y0_[i];
    position[3 * i + 2] = z;
    velocity[3 * i] = 0.0;
    velocity[3 * i + 1] = 0.0;
    velocity[3 * i + 2] = kinematicVelocity(c.field, c.velocity_m_s, r_[i], c.bedRadius_m, t, c.period_s);
  }
}

}  // namespace fbmr
