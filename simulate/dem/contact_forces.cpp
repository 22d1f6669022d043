#include "simulate/dem/contact_forces.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <utility>
#include <vector>

#include <omp.h>

#include "simulate/dem/contact/contact_laws.h"
#include "simulate/dem/contact/evaluate_contact.h"
#include "simulate/dem/pair_kernel.h"
#include "simulate/dem/pair_schedule.h"

namespace fbmr::dem {

namespace {

// True if every particle has the same radius and mass: the pair constants are then computed once.
bool monodisperse(const ParticleState& s) noexcept {
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s.radius[i] != s.radius[0] || s.mass[i] != s.mass[0]) return false;
  return true;
}

}  // namespace

void ContactForces::resize(std::size_t n) {
  for (auto& w : wallSpring)
    if (w.size() != n) {
      w.resize(n);
      monodisperse_ = -1;
    }
  if (wallTouching_.size() != n) wallSpringsChanged();
}

void ContactForces::wallSpringsChanged() {
  const std::size_t n = wallSpring[0].size();
  wallTouching_.assign(n, 0);
  for (int w = 0; w < wallCount; ++w)
    for (std::size_t i = 0; i < n; ++i)
      if (wallSpring[w].x[i] != 0.0 || wallSpring[w].y[i] != 0.0 || wallSpring[w].z[i] != 0.0)
        wallTouching_[i] |= static_cast<std::uint8_t>(1u << w);
}

// Pairs in blocks of S = s.pairBlockRows rows: block b holds the pairs whose row i is in
// [bS, (b+1)S) and may write rows [bS, (b+C)S), C = c_pairBlockColours, so blocks less than C
// apart share rows. Blocks of one colour (b mod C) never do; each row receives the sums of its
// blocks in colour order (pair_schedule.h: each thread runs a contiguous run of blocks colour by
// colour, waiting only for lower-colour blocks of other threads within reach). Within a block,
// pairs add their results in pair order; pairs reaching beyond (b+C)S are added after all
// blocks, in block and pair order. So each particle's sum runs in one fixed order for any
// thread count.
void ContactForces::permuteRows(const std::vector<std::uint32_t>& order) {
  for (auto& w : wallSpring)
    for (std::vector<double>* a : {&w.x, &w.y, &w.z}) {
      std::vector<double> out(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) out[k] = (*a)[order[k]];
      a->swap(out);
    }
  wallSpringsChanged();
}

void ContactForces::beginPairs(const ParticleState& s, NeighbourList& list, double dt, Vec3Array& force,
                               Vec3Array& torque, double rowCostInPairs) {
  resize(s.size());
  if (monodisperse_ < 0) monodisperse_ = monodisperse(s) ? 1 : 0;
  const std::size_t n = s.size();
  const ContactMaterial& mat = config_.particle;
  PairKernelArgs& a = pairArgs_;
  a = PairKernelArgs{};
  a.px = s.position.x.data();
  a.py = s.position.y.data();
  a.pz = s.position.z.data();
  a.vx = s.velocity.x.data();
  a.vy = s.velocity.y.data();
  a.vz = s.velocity.z.data();
  a.wx = s.angularVelocity.x.data();
  a.wy = s.angularVelocity.y.data();
  a.wz = s.angularVelocity.z.data();
  a.radius = s.radius.data();
  a.mass = s.mass.data();
  a.row = list.rows().data();
  a.partner = list.partners().data();
  a.sx = list.spring.x.data();
  a.sy = list.spring.y.data();
  a.sz = list.spring.z.data();
  a.fx = force.x.data();
  a.fy = force.y.data();
  a.fz = force.z.data();
  a.tx = torque.x.data();
  a.ty = torque.y.data();
  a.tz = torque.z.data();
  a.material = mat;
  a.Estar_pa = contact::effectiveYoungs(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  a.Gstar_pa = contact::effectiveShear(mat.youngs_pa, mat.poisson, mat.youngs_pa, mat.poisson);
  a.dt_s = dt;
  a.mono = monodisperse_ == 1;
  a.monoK = n ? withContactLaw(mat.law,
                               [&](auto law) {
                                 return decltype(law)::pairConstants(mat, a.Estar_pa, a.Gstar_pa, 0.5 * s.radius[0],
                                                                     0.5 * s.mass[0]);
                               })
              : PairConstants{0, 0, 0, 0};
  a.monoRadius_m = n ? s.radius[0] : 0.0;
  PairPass& p = pass_;
  p.n = n;
  p.rowsPerBlock = s.pairBlockRows ? s.pairBlockRows : std::max<std::size_t>(n, 1);
  p.blocks = (n + p.rowsPerBlock - 1) / p.rowsPerBlock;
  p.offsets = list.offsets().data();
  p.force = &force;
  p.torque = &torque;
  farPairs_.resize(p.blocks);
  // A block's cost, in screened list entries: its entries, its touching pairs of the last pass
  // (the contact law, c_contactCostInPairs entries each) and the caller's work on its rows.
  constexpr double c_contactCostInPairs = 8.0;
  if (blockContacts_.size() != p.blocks) blockContacts_.assign(p.blocks, 0);
  blockCostPrefix_.assign(p.blocks + 1, 0.0);
  for (std::size_t b = 0; b < p.blocks; ++b) {
    const std::size_t rowBegin = b * p.rowsPerBlock, rowEnd = std::min(n, rowBegin + p.rowsPerBlock);
    blockCostPrefix_[b + 1] = blockCostPrefix_[b] + static_cast<double>(p.offsets[rowEnd] - p.offsets[rowBegin]) +
                              c_contactCostInPairs * static_cast<double>(blockContacts_[b]) +
                              rowCostInPairs * static_cast<double>(rowEnd - rowBegin);
  }
  blockFlags_.beginPass(p.blocks);
}

void ContactForces::pairsOfThread() {
  const PairPass& p = pass_;
  const auto threads = static_cast<std::size_t>(omp_get_num_threads());
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
  {
    threadBlocks_ = splitByCost(blockCostPrefix_, balance_.shares(threads));
    threadTally_.assign(threads, PairKernelTally{});
    threadStart_.resize(threads);
  }
  if (threads > 1) threadStart_[t] = std::chrono::steady_clock::now();
  const std::size_t first = threadBlocks_[t], last = threadBlocks_[t + 1];
  constexpr std::size_t C = c_pairBlockColours;
  // A block within reach of another thread's run may wait for it; within each colour such
  // blocks come after the interior ones, so that the other thread has a whole colour's work
  // of slack to finish the lower colour it waits for.
  const std::size_t interiorBegin = first + (C - 1), interiorEnd = last >= C - 1 ? last - (C - 1) : 0;
  PairKernelTally tally;
  auto runBlock = [&](std::size_t b) {
    for (std::size_t d = b >= C - 1 ? b - (C - 1) : 0; d < std::min(p.blocks, b + C); ++d)
      if ((d < first || d >= last) && d % C < b % C) blockFlags_.waitDone(d);
    const std::size_t rowBegin = b * p.rowsPerBlock, rowEnd = std::min(p.n, rowBegin + p.rowsPerBlock);
    const auto jLimit = static_cast<std::uint32_t>(std::min(p.n, rowBegin + C * p.rowsPerBlock));
    farPairs_[b].clear();
    const PairKernelTally k = evaluatePairs(pairArgs_, p.offsets[rowBegin], p.offsets[rowEnd], jLimit, farPairs_[b]);
    tally.contacts += k.contacts;
    tally.maxOverlapFraction = std::max(tally.maxOverlapFraction, k.maxOverlapFraction);
    blockContacts_[b] = k.contacts;
    blockFlags_.markDone(b);
  };
  for (std::size_t colour = 0; colour < C; ++colour) {
    const std::size_t start = first + (colour + C - first % C) % C;
    for (std::size_t b = start; b < last; b += C)
      if (b >= interiorBegin && b < interiorEnd) runBlock(b);
    for (std::size_t b = start; b < last; b += C)
      if (b < interiorBegin || b >= interiorEnd) runBlock(b);
  }
  threadTally_[t] = tally;
}

void ContactForces::threadDone() {
  const auto threads = static_cast<std::size_t>(omp_get_num_threads());
  if (threads < 2) return;
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - threadStart_[t]).count();
  balance_.record(t, blockCostPrefix_[threadBlocks_[t + 1]] - blockCostPrefix_[threadBlocks_[t]], seconds);
}

std::pair<std::size_t, std::size_t> ContactForces::rowsOfThread() const {
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  const PairPass& p = pass_;
  return {std::min(p.n, threadBlocks_[t] * p.rowsPerBlock), std::min(p.n, threadBlocks_[t + 1] * p.rowsPerBlock)};
}

void ContactForces::waitForRows(std::size_t rowBegin, std::size_t rowEnd) const {
  const PairPass& p = pass_;
  if (rowBegin >= rowEnd) return;
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  constexpr std::size_t C = c_pairBlockColours;
  const std::size_t firstBlock = rowBegin / p.rowsPerBlock, lastBlock = (rowEnd - 1) / p.rowsPerBlock;
  // Block d reads and writes rows [dS, (d + C)S): those that reach [rowBegin, rowEnd).
  for (std::size_t d = firstBlock >= C - 1 ? firstBlock - (C - 1) : 0; d <= lastBlock && d < p.blocks; ++d)
    if (d < threadBlocks_[t] || d >= threadBlocks_[t + 1]) blockFlags_.waitDone(d);
}

std::size_t ContactForces::firstRowOnlyThisThreadTouches() const {
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  const PairPass& p = pass_;
  const auto [rowBegin, rowEnd] = rowsOfThread();
  if (t == 0) return rowBegin;
  // Block d touches rows [dS, (d + C)S): the last of the lower threads' blocks reaches below
  // (first + C - 1)S.
  return std::clamp((threadBlocks_[t] + c_pairBlockColours - 1) * p.rowsPerBlock, rowBegin, rowEnd);
}

ContactStats ContactForces::endPairs() {
  ContactStats stats;
  double worst = 0.0;
  for (const PairKernelTally& k : threadTally_) {
    stats.pairContacts += k.contacts;
    worst = std::max(worst, k.maxOverlapFraction);
  }
  Vec3Array& force = *pass_.force;
  Vec3Array& torque = *pass_.torque;
  std::uint64_t far = 0;
  for (const auto& block : farPairs_) {
    far += block.size();
    for (const FarPair& q : block) {
      force.x[q.i] += q.fx;
      force.y[q.i] += q.fy;
      force.z[q.i] += q.fz;
      torque.x[q.i] += q.tx;
      torque.y[q.i] += q.ty;
      torque.z[q.i] += q.tz;
      force.x[q.j] -= q.fx;
      force.y[q.j] -= q.fy;
      force.z[q.j] -= q.fz;
      torque.x[q.j] += q.tx;
      torque.y[q.j] += q.ty;
      torque.z[q.j] += q.tz;
    }
  }
  stats.farPairContacts = far;
  stats.maxOverlapFraction = worst;
  return stats;
}

bool ContactForces::pairsStayInTheirBlocks(const ParticleState& s, const NeighbourList& list) {
  const std::size_t n = s.size();
  const std::size_t rowsPerBlock = s.pairBlockRows ? s.pairBlockRows : std::max<std::size_t>(n, 1);
  if (list.builds() == inBlocksBuild_ && rowsPerBlock == inBlocksRows_) return inBlocks_;
  // Partners are sorted within each row, so a row's last partner is its farthest.
  const auto& off = list.offsets();
  const auto& partner = list.partners();
  bool inside = true;
  for (std::size_t i = 0; inside && i + 1 < off.size(); ++i)
    if (off[i + 1] > off[i]) inside = partner[off[i + 1] - 1] < (i / rowsPerBlock + c_pairBlockColours) * rowsPerBlock;
  inBlocksBuild_ = list.builds();
  inBlocksRows_ = rowsPerBlock;
  inBlocks_ = inside;
  return inside;
}

WallKernel ContactForces::wallKernel(const ParticleState& s, double dt) {
  resize(s.size());
  if (monodisperse_ < 0) monodisperse_ = monodisperse(s) ? 1 : 0;
  const ContactMaterial& pm = config_.particle;
  WallKernel k{};
  k.material = config_.wall;
  k.Estar_pa = contact::effectiveYoungs(pm.youngs_pa, pm.poisson, k.material.youngs_pa, k.material.poisson);
  k.Gstar_pa = contact::effectiveShear(pm.youngs_pa, pm.poisson, k.material.youngs_pa, k.material.poisson);
  k.mono = monodisperse_ == 1;
  k.monoK = s.size() ? withContactLaw(k.material.law,
                                      [&](auto law) {
                                        return decltype(law)::pairConstants(k.material, k.Estar_pa, k.Gstar_pa,
                                                                            s.radius[0], s.mass[0]);
                                      })
                     : PairConstants{0, 0, 0, 0};
  k.bedRadius_m = config_.bedRadius_m;
  k.height_m = config_.domainHeight_m;
  k.dt_s = dt;
  k.lid = config_.lid;
  k.mass = s.mass.data();
  for (int w = 0; w < wallCount; ++w) {
    k.sx[w] = wallSpring[w].x.data();
    k.sy[w] = wallSpring[w].y.data();
    k.sz[w] = wallSpring[w].z.data();
  }
  k.touching = wallTouching_.data();
  return k;
}

// Per particle: the pair torques scaled by the radius, then the walls (WallKernel::addRows), in
// chunks of rows.
void ContactForces::walls(const ParticleState& s, double dt, Vec3Array& force, Vec3Array& torque, ContactStats& stats) {
  const std::size_t n = s.size();
  const WallKernel kernel = wallKernel(s, dt);
  constexpr std::size_t chunk = 256;
  std::vector<WallTally> tallies((n + chunk - 1) / chunk);
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static)
  for (std::size_t c = 0; c < tallies.size(); ++c)
    kernel.addRows(s, c * chunk, std::min(n, (c + 1) * chunk), force, torque, tallies[c]);
  WallTally total;
  for (const WallTally& t : tallies) total.merge(t);
  stats.wallContacts = total.contacts;
  stats.maxOverlapFraction = std::max(stats.maxOverlapFraction, total.worstOverlapFraction);
  std::copy(std::begin(total.force_N), std::end(total.force_N), std::begin(stats.wallForce_N));
}

ContactStats ContactForces::computePairs(const ParticleState& s, NeighbourList& list, double dt, Vec3Array& force,
                                         Vec3Array& torque) {
  const auto t0 = std::chrono::steady_clock::now();
  beginPairs(s, list, dt, force, torque);
#pragma omp parallel if (s.size() >= c_minParallelParticles)
  {
    pairsOfThread();
    threadDone();
  }
  const ContactStats stats = endPairs();
  pairSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

ContactStats ContactForces::compute(const ParticleState& s, NeighbourList& list, double dt, Vec3Array& force,
                                    Vec3Array& torque) {
  std::fill(torque.x.begin(), torque.x.end(), 0.0);
  std::fill(torque.y.begin(), torque.y.end(), 0.0);
  std::fill(torque.z.begin(), torque.z.end(), 0.0);
  ContactStats stats = computePairs(s, list, dt, force, torque);
  const auto t0 = std::chrono::steady_clock::now();
  walls(s, dt, force, torque, stats);
  wallSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

WorstContact findWorstContact(const ParticleState& s, const NeighbourList& list, const DemConfig& config) {
  WorstContact worst;
  const auto& p = s.position;
  for (std::uint32_t i = 0; i + 1 < list.offsets().size(); ++i) {
    for (std::uint32_t k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k) {
      const std::uint32_t j = list.partners()[k];
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      const double delta = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      const double f = delta / (2.0 * std::min(s.radius[i], s.radius[j]));
      if (f > worst.overlapFraction) worst = {i, j, f};
    }
    const double rc = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]), Ri = s.radius[i];
    const double walls[wallCount] = {rc + Ri - config.bedRadius_m, Ri - p.z[i],
                                     config.lid ? p.z[i] + Ri - config.domainHeight_m : -1.0};
    for (int w = 0; w < wallCount; ++w)
      if (walls[w] / (2.0 * Ri) > worst.overlapFraction) worst = {i, -1 - w, walls[w] / (2.0 * Ri)};
  }
  return worst;
}

}  // namespace fbmr::dem
