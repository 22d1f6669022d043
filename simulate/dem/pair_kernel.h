// The pair kernel: every pair of the Verlet half list, in chunks: a screening pass (positions
// only) gives the pairs that do not touch their exact zeros and lists the touching ones, then the
// contact law (contact/evaluate_contact.h, branch-free) runs on those alone, four at a time as
// SIMD: AVX2 where the CPU has it, SSE2 otherwise, with the same IEEE operations (no FMA) and so
// the same bits either way. Each lane is one pair on its own, so a pair's bits do not depend on
// which pairs share its vector. A pair that does not touch forgets its tangential spring.
#pragma once

#include <cstddef>
#include <cstdint>

#include "simulate/dem/contact/evaluate_contact.h"
#include "simulate/dem/dem_config.h"

namespace fbmr::dem {

inline constexpr std::size_t c_pairRecord = 6;

struct PairKernelArgs {
  // Particles (SoA): position (m), velocity (m/s), angular velocity (rad/s), radius (m), mass (kg).
  const double *px, *py, *pz, *vx, *vy, *vz, *wx, *wy, *wz, *radius, *mass;
  // Pairs: row i and partner j (i < j), the tangential spring (m, updated) and whether it touched.
  const std::uint32_t *row, *partner;
  double *sx, *sy, *sz;
  std::uint8_t* touching;
  // Out, per pair k: one record of c_pairRecord doubles at result + c_pairRecord k, the force on
  // i (N) and n x F_t (N; the torque on either partner over its radius): [Fx Fy Fz Tx Ty Tz].
  // One record per pair, so that the gather's reverse (scattered) reads touch one or two cache
  // lines per pair instead of six.
  double* result;
  ContactMaterial material;
  double Estar_pa, Gstar_pa, dt_s;
  // Monodisperse beds: every pair has the constants monoK and radii monoRadius_m (no per-pair roots).
  bool mono;
  PairConstants monoK;
  double monoRadius_m;
};

struct PairKernelTally {
  std::uint64_t contacts = 0;
  double maxOverlapFraction = 0.0;  // largest overlap / smaller diameter
};

// Evaluates pairs begin .. end-1; independent pairs, so any split over threads gives the same bits.
PairKernelTally evaluatePairs(const PairKernelArgs& args, std::size_t begin, std::size_t end) noexcept;

}  // namespace fbmr::dem
