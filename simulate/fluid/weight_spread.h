// Deterministic spread of per-particle quantities onto the cells with a VoidageField's weights:
// cell[c] = sum_i w_ic q_i (docs/physics.md 5.6), the same bits for any thread count. Used for the solid
// volume (the voidage) and for the gas's share of the drag (the coupling).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "simulate/fluid/voidage.h"

namespace fbmr::fluid {

// out[q][c] = sum_i w_ic value(i)[q] over the field's particles, for an N-vector per particle
// (value(i) returns std::array<double, N>). Fixed blocks of 4096 particles, each summed over its
// weights in order (one loop over the block's weights, each knowing its particle: no loop per
// particle whose varying trip count mispredicts), and the blocks' cell sums added in block order.
// Each block's sums are cleared where they are read, over the range of cells it touched (rows are
// sorted in space, so a block touches a few layers; a block that did not touch a cell holds 0
// there, and x + 0 = x: skipping it changes no bit). Returns sum_i value(i), summed the same way.
template <std::size_t N, class Value>
std::array<double, N> spreadInBlocks(const VoidageField& field, std::size_t cells, const Value& value,
                                     const std::array<double*, N>& out, SpreadScratch& scratch) {
  constexpr std::size_t block = 4096;  // particles
  const std::size_t n = field.particleCount(), blocks = (n + block - 1) / block, perBlock = N * cells;
  const bool parallel = n >= c_minParallelSpheres;
  if (scratch.sums.size() < blocks * perBlock) scratch.sums.resize(blocks * perBlock, 0.0);
  scratch.totals.assign(N * blocks, 0.0);
  scratch.touched.assign(2 * blocks, 0);
  const CellWeight* w = field.allWeights().data();
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
  for (std::size_t b = 0; b < blocks; ++b) {
    double* sums = scratch.sums.data() + b * perBlock;
    const std::size_t end = std::min(n, (b + 1) * block);
    std::array<double, N> total{};
    for (std::size_t i = b * block; i < end; ++i) {
      const std::array<double, N> q = value(i);
      for (std::size_t m = 0; m < N; ++m) total[m] += q[m];
    }
    std::size_t first = cells, last = 0;
    for (std::size_t e = field.firstWeight(b * block); e < field.firstWeight(end); ++e) {
      const std::array<double, N> q = value(w[e].particle);
      double* cell = sums + N * w[e].cell;
      for (std::size_t m = 0; m < N; ++m) cell[m] += w[e].weight * q[m];
      first = std::min<std::size_t>(first, w[e].cell);
      last = std::max<std::size_t>(last, w[e].cell);
    }
    std::copy(total.begin(), total.end(), scratch.totals.begin() + static_cast<std::ptrdiff_t>(N * b));
    scratch.touched[2 * b] = first, scratch.touched[2 * b + 1] = first < cells ? last + 1 : first;
  }
  constexpr std::size_t range = 256;  // cells per range of the reduction
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t c0 = 0; c0 < cells; c0 += range) {
    const std::size_t c1 = std::min(cells, c0 + range);
    double sum[N * range] = {};
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t from = std::max(c0, scratch.touched[2 * b]), to = std::min(c1, scratch.touched[2 * b + 1]);
      double* f = scratch.sums.data() + b * perBlock;
      for (std::size_t j = N * from; j < N * to; ++j) {
        sum[j - N * c0] += f[j];
        f[j] = 0.0;
      }
    }
    for (std::size_t c = c0; c < c1; ++c)
      for (std::size_t m = 0; m < N; ++m) out[m][c] = sum[N * (c - c0) + m];
  }
  std::array<double, N> total{};
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t m = 0; m < N; ++m) total[m] += scratch.totals[N * b + m];
  return total;
}

}  // namespace fbmr::fluid
