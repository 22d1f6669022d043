#include "simulate/dem/particle_state.h"

#include "common/sphere_volume.h"

namespace fbmr::dem {

void ParticleState::initialise(const std::vector<double>& radii, double density) {
  const std::size_t n = radii.size();
  radius = radii;
  mass.resize(n);
  invMass.resize(n);
  invInertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = radii[i];
    mass[i] = density * sphereVolume(r);
    invMass[i] = 1.0 / mass[i];
    invInertia[i] = 1.0 / (0.4 * mass[i] * r * r);
  }
  for (Vec3Array* a : {&position, &velocity, &angularVelocity, &accel1, &accel2, &vel1, &vel2, &alpha1, &alpha2})
    a->resize(n);
  historyDepth = 0;
  id.resize(n);
  for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
}

namespace {
template <class T>
void permuteVector(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

void ParticleState::permute(const std::vector<std::uint32_t>& order) {
  for (Vec3Array* a : {&position, &velocity, &angularVelocity, &accel1, &accel2, &vel1, &vel2, &alpha1, &alpha2}) {
    permuteVector(a->x, order);
    permuteVector(a->y, order);
    permuteVector(a->z, order);
  }
  for (std::vector<double>* v : {&radius, &mass, &invMass, &invInertia}) permuteVector(*v, order);
  permuteVector(id, order);
}

}  // namespace fbmr::dem
