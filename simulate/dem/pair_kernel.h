// The pair kernel: every pair of the Verlet half list, in chunks: a screening pass (positions
// only) resets the springs of the pairs that do not touch and lists the touching ones, then the
// contact law (contact/evaluate_contact.h, branch-free) runs on those alone, four at a time as
// SIMD: AVX2 where the CPU has it, SSE2 otherwise, with the same IEEE operations (no FMA) and so
// the same bits either way. Each lane is one pair on its own, so a pair's bits do not depend on
// which pairs share its vector. A pair that does not touch forgets its tangential spring.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "simulate/dem/contact/contact_laws.h"
#include "simulate/dem/contact/evaluate_contact.h"
#include "simulate/dem/dem_config.h"

namespace fbmr::dem {

// A touching pair whose partner j lies beyond the rows its block may write (pair_kernel.cpp):
// its result, added to both particles after the coloured passes, serially in pair order.
struct FarPair {
  std::uint32_t i, j;
  double fx, fy, fz;  // force on i (N); j gets minus this
  double tx, ty, tz;  // n x F_t (N): the torque on either partner over its radius
};

struct PairKernelArgs {
  // Particles (SoA): position (m), velocity (m/s), angular velocity (rad/s), radius (m), mass (kg).
  const double *px, *py, *pz, *vx, *vy, *vz, *wx, *wy, *wz, *radius, *mass;
  // Pairs: row i and partner j (i < j) and the tangential spring (m, updated).
  const std::uint32_t *row, *partner;
  double *sx, *sy, *sz;
  // Out, added per particle: force (N) and n x F_t (N; torque over the particle's radius). A pair
  // adds F to i and -F to j, and n x F_t to both, in pair order.
  double *fx, *fy, *fz, *tx, *ty, *tz;
  ContactMaterial material;
  double Estar_pa, Gstar_pa, dt_s;
  // Monodisperse beds: every pair has the constants monoK (of material.law) and radii monoRadius_m
  // (no per-pair roots).
  bool mono;
  PairConstants monoK;
  double monoRadius_m;
};

struct PairKernelTally {
  std::uint64_t contacts = 0;
  double maxOverlapFraction = 0.0;  // largest overlap / smaller diameter
};

// Evaluates pairs begin .. end-1 and adds their results to the particles, in pair order; a pair
// whose partner j is at or beyond row jLimit is appended to `far` instead (its particles may be
// written by another thread). The caller makes sure no two concurrent calls write the same rows.
PairKernelTally evaluatePairs(const PairKernelArgs& args, std::size_t begin, std::size_t end, std::uint32_t jLimit,
                              std::vector<FarPair>& far);

}  // namespace fbmr::dem
