#include "simulate/dem/state_validation.h"

#include <cmath>

#include "common/errors.h"
#include "common/format.h"
#include "common/h5.h"
#include "common/snapshot_file.h"

namespace fbmr::dem {

namespace {

std::string particleName(const ParticleState& s, std::size_t row) {
  return "particle " + std::to_string(s.id[row]) + " (row " + std::to_string(row) + ")";
}

void requireFinite(const Vec3Array& a, const ParticleState& s, const std::string& path, const char* dataset) {
  if (!dataset) return;
  const double* components[3] = {a.x.data(), a.y.data(), a.z.data()};
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(components[c][i]))
        throw InputError(path + ": " + dataset + ": " + particleName(s, i) + " has " + "xyz"[c] + " = " +
                         formatted("%g", components[c][i]) + " (not finite)");
}

}  // namespace

void validateStateValues(const ParticleState& s, const std::string& path, const StateDatasets& datasets) {
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!(s.radius[i] > 0.0) || !std::isfinite(s.radius[i]))
      throw InputError(path + ": " + datasets.radius + ": " + particleName(s, i) + " has radius " +
                       formatted("%g", s.radius[i]) + " m (must be finite and > 0)");
  requireFinite(s.position, s, path, datasets.position);
  requireFinite(s.velocity, s, path, datasets.velocity);
  requireFinite(s.angularVelocity, s, path, datasets.angularVelocity);
}

void validateStateInDomain(const ParticleState& s, const std::string& path, const StateDatasets& datasets,
                           const StateBounds& bounds) {
  const double R = bounds.bedRadius_m, H = bounds.domainHeight_m;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double x = s.position.x[i], y = s.position.y[i], z = s.position.z[i], r = s.radius[i];
    const bool inside = std::hypot(x, y) < R + r && z > -r && z < H + r;
    if (!inside)
      throw InputError(path + ": " + datasets.position + ": " + particleName(s, i) + " at (" + formatted("%g", x) +
                       ", " + formatted("%g", y) + ", " + formatted("%g", z) +
                       ") m is outside the domain (radius bed.diameter_m / 2 = " + formatted("%g", R) +
                       " m, 0 <= z <= bed.height_m = " + formatted("%g", H) + " m)");
  }
}

void validateParticleState(const ParticleState& s, const std::string& path, const StateDatasets& datasets,
                           const StateBounds& bounds) {
  validateStateValues(s, path, datasets);
  validateStateInDomain(s, path, datasets, bounds);
}

const StateDatasets& initialStateDatasets(const std::string& path) {
  h5::Handle f = h5::openForReading(path);
  const bool recording =
      h5::hasAttribute(f.get(), "format") && h5::readStringAttribute(f.get(), "format", path) == c_snapshotFormat.name;
  return recording ? c_recordingDatasets : c_stateFileDatasets;
}

}  // namespace fbmr::dem
