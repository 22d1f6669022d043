#include "simulate/dem/dem_system.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <span>
#include <string>

#include <omp.h>

#include "common/errors.h"
#include "common/format.h"
#include "simulate/ab3.h"
#include "simulate/dem/contact_time_step.h"

namespace fbmr::dem {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }
}  // namespace

namespace {
// Rows ordered by the cell (z-major, then y, then x) of the neighbour list's grid (binIntoCells), so
// that neighbours sit close in memory and a particle's neighbours are at most about two layers of
// cells further down the rows; a stable sort keeps the given order within a cell.
std::vector<std::uint32_t> spatialOrder(const ParticleState& s, double skin_m) {
  const std::size_t n = s.size();
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  if (n < 2) return order;
  const std::vector<std::uint32_t> cell = binIntoCells(s, skin_m).cellOf;
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return cell[a] < cell[b]; });
  return order;
}

// Rows per pair-loop block (contact_forces.cpp): the smallest multiple of 64 rows such that
// c_pairBlockColours - 1 blocks hold the farthest neighbour of the list (j - i), so that no pair
// reaches beyond the rows its block may write; at least 256 rows, so that a bed that starts
// apart (few or no pairs) does not get blocks so small that every later contact is a far pair.
std::uint32_t pairBlockRowsFor(const NeighbourList& list, std::size_t n) {
  std::uint32_t span = 0;
  const auto& off = list.offsets();
  const auto& partner = list.partners();
  for (std::size_t i = 0; i + 1 < off.size(); ++i)
    if (off[i + 1] > off[i]) span = std::max(span, static_cast<std::uint32_t>(partner[off[i + 1] - 1] - i));
  const std::size_t reach = c_pairBlockColours - 1;
  const std::size_t rows = std::max<std::size_t>(256, ((span + reach - 1) / reach + 63) / 64 * 64);
  return static_cast<std::uint32_t>(std::max<std::size_t>(1, std::min(rows, n)));
}

// The first row in [begin, end) whose state is not finite or that is outside the domain (its
// centre beyond the wall or the plate by more than its radius), or s.size() if none.
std::size_t firstEscapedRow(const ParticleState& s, const DemConfig& config, std::size_t begin, std::size_t end) {
  const double Rw = config.bedRadius_m, H = config.domainHeight_m;
  for (std::size_t i = begin; i < end; ++i) {
    const double x = s.position.x[i], y = s.position.y[i], z = s.position.z[i];
    const double r = s.radius[i];
    const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(s.velocity.x[i]) &&
                        std::isfinite(s.velocity.y[i]) && std::isfinite(s.velocity.z[i]) &&
                        std::isfinite(s.angularVelocity.x[i]) && std::isfinite(s.angularVelocity.y[i]) &&
                        std::isfinite(s.angularVelocity.z[i]);
    const bool inside = x * x + y * y < (Rw + r) * (Rw + r) && z > -r && z < H + r;
    if (!finite || !inside) return i;
  }
  return s.size();
}

// Rows per chunk of the per-particle passes (the AB3 pass's walls and update, the force sums).
constexpr std::size_t c_rowChunk = 256;

// sum_i (x_i, y_i, z_i) over chunks of c_rowChunk rows, added in chunk order (any thread count:
// the same bits).
Vec chunkedSum(std::span<const double> x, std::span<const double> y, std::span<const double> z) {
  const std::size_t n = x.size(), chunks = (n + c_rowChunk - 1) / c_rowChunk;
  std::vector<Vec> partial(chunks, Vec{0.0, 0.0, 0.0});
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    Vec p{0.0, 0.0, 0.0};
    for (std::size_t i = c * c_rowChunk; i < std::min(n, (c + 1) * c_rowChunk); ++i) {
      p.x += x[i];
      p.y += y[i];
      p.z += z[i];
    }
    partial[c] = p;
  }
  Vec total{0.0, 0.0, 0.0};
  for (const Vec& p : partial) total = {total.x + p.x, total.y + p.y, total.z + p.z};
  return total;
}
// The arrays and constants of the AB3 update of a range of rows (docs/physics.md 6.1).
struct Ab3Rows {
  double *px, *py, *pz, *vx, *vy, *vz, *wx, *wy, *wz;                 // state, updated
  const double *v1x, *v1y, *v1z, *a1x, *a1y, *a1z, *b1x, *b1y, *b1z;  // history slot 1 (n-1)
  double *v2x, *v2y, *v2z, *a2x, *a2y, *a2z, *b2x, *b2y, *b2z;        // slot 2 (n-2), overwritten with n
  double *fx, *fy, *fz, *tx, *ty, *tz;                                // force and torque, read, then zeroed
  const double *im, *ii, *rad, *refX, *refY, *refZ;                   // 1/m, 1/I, radius; positions at the list's build
  const double *ex, *ey, *ez;                                         // the external models' force (N), or null
  Ab3Coefficients ab3;
  double h, g, bedRadius_m, height_m, rebuildDisplacement2_m2;
  // Every particle alike (ContactForces' monodisperse test): 1/m, 1/I and the radius are these
  // constants, the values every row of im, ii and rad holds (the same bits, 3 arrays fewer to stream).
  bool mono;
  double monoInvMass, monoInvInertia, monoRadius_m;
};

struct Ab3RowFlags {
  int escaped;  // some row has a non-finite state or is outside the domain
  int moved;    // some row moved beyond half the skin since the list was built
};

// Rows [begin, end): the AB3 step (simulate/ab3.h) of the position, velocity and
// angular velocity (SIMD); force and torque are left as zeros for the next step. External: whether
// u.ex.. hold the external models' force; Mono: u.mono (template parameters: a branch in the loop
// would keep it scalar).
template <bool External, bool Mono>
[[gnu::always_inline]] inline Ab3RowFlags ab3UpdateRowsOf(const Ab3Rows& u, std::size_t begin, std::size_t end) {
  // Raw pointers: no two of the arrays alias.
  double* __restrict px = u.px, * __restrict py = u.py, * __restrict pz = u.pz;
  double* __restrict vx = u.vx, * __restrict vy = u.vy, * __restrict vz = u.vz;
  double* __restrict wx = u.wx, * __restrict wy = u.wy, * __restrict wz = u.wz;
  const double* __restrict v1x = u.v1x, * __restrict v1y = u.v1y, * __restrict v1z = u.v1z;
  double* __restrict v2x = u.v2x, * __restrict v2y = u.v2y, * __restrict v2z = u.v2z;
  const double* __restrict a1x = u.a1x, * __restrict a1y = u.a1y, * __restrict a1z = u.a1z;
  double* __restrict a2x = u.a2x, * __restrict a2y = u.a2y, * __restrict a2z = u.a2z;
  const double* __restrict b1x = u.b1x, * __restrict b1y = u.b1y, * __restrict b1z = u.b1z;
  double* __restrict b2x = u.b2x, * __restrict b2y = u.b2y, * __restrict b2z = u.b2z;
  double* __restrict fx = u.fx, * __restrict fy = u.fy, * __restrict fz = u.fz;
  double* __restrict tx = u.tx, * __restrict ty = u.ty, * __restrict tz = u.tz;
  const double* __restrict im = u.im, * __restrict ii = u.ii, * __restrict rad = u.rad;
  const double* __restrict refX = u.refX, * __restrict refY = u.refY, * __restrict refZ = u.refZ;
  const double* __restrict ex = u.ex, * __restrict ey = u.ey, * __restrict ez = u.ez;
  const Ab3Coefficients ab3 = u.ab3;
  const double h = u.h, g = u.g;
  const double Rw = u.bedRadius_m, H = u.height_m, limit2 = u.rebuildDisplacement2_m2;
  // The checks are reductions of doubles, not of flags: a flag needs a select per row, which SSE2
  // cannot vectorise, and would keep the whole loop scalar. Each is exact in any order:
  //   nonFinite = sum of 0 x over the new state: 0 if every value is finite, else NaN;
  //   insideMargin = min of (Rw + r)^2 - rc^2, z + r, H + r - z: > 0 iff every row is inside
  //     (the sign of a difference of doubles is that of the comparison it replaces);
  //   maxMoved2 = max of the squared displacement since the list was built.
  double nonFinite = 0.0, insideMargin = std::numeric_limits<double>::infinity(), maxMoved2 = 0.0;
#pragma omp simd reduction(+ : nonFinite) reduction(min : insideMargin) reduction(max : maxMoved2)
  for (std::size_t i = begin; i < end; ++i) {
    const double ux = vx[i], uy = vy[i], uz = vz[i];
    double Fx = fx[i], Fy = fy[i], Fz = fz[i];
    if constexpr (External) Fx += ex[i], Fy += ey[i], Fz += ez[i];
    const double invM = Mono ? u.monoInvMass : im[i], invI = Mono ? u.monoInvInertia : ii[i];
    const double ax = Fx * invM, ay = Fy * invM, az = Fz * invM - g;
    const double bx = tx[i] * invI, by = ty[i] * invI, bz = tz[i] * invI;
    fx[i] = 0.0;
    fy[i] = 0.0;
    fz[i] = 0.0;
    tx[i] = 0.0;
    ty[i] = 0.0;
    tz[i] = 0.0;
    const double x = px[i] + ab3Increment(ab3, h, ux, v1x[i], v2x[i]);
    const double y = py[i] + ab3Increment(ab3, h, uy, v1y[i], v2y[i]);
    const double z = pz[i] + ab3Increment(ab3, h, uz, v1z[i], v2z[i]);
    const double nvx = ux + ab3Increment(ab3, h, ax, a1x[i], a2x[i]);
    const double nvy = uy + ab3Increment(ab3, h, ay, a1y[i], a2y[i]);
    const double nvz = uz + ab3Increment(ab3, h, az, a1z[i], a2z[i]);
    const double ox = wx[i] + ab3Increment(ab3, h, bx, b1x[i], b2x[i]);
    const double oy = wy[i] + ab3Increment(ab3, h, by, b1y[i], b2y[i]);
    const double oz = wz[i] + ab3Increment(ab3, h, bz, b1z[i], b2z[i]);
    px[i] = x;
    py[i] = y;
    pz[i] = z;
    vx[i] = nvx;
    vy[i] = nvy;
    vz[i] = nvz;
    wx[i] = ox;
    wy[i] = oy;
    wz[i] = oz;
    v2x[i] = ux;
    v2y[i] = uy;
    v2z[i] = uz;  // becomes slot 1 after the caller's swap
    a2x[i] = ax;
    a2y[i] = ay;
    a2z[i] = az;
    b2x[i] = bx;
    b2y[i] = by;
    b2z[i] = bz;
    // Escape on the new state, and the displacement since the neighbour list was built.
    const double r = Mono ? u.monoRadius_m : rad[i];
    nonFinite += 0.0 * x + 0.0 * y + 0.0 * z + 0.0 * nvx + 0.0 * nvy + 0.0 * nvz + 0.0 * ox + 0.0 * oy + 0.0 * oz;
    const double wallMargin = (Rw + r) * (Rw + r) - (x * x + y * y), plateMargin = z + r, topMargin = (H + r) - z;
    insideMargin = wallMargin < insideMargin ? wallMargin : insideMargin;
    insideMargin = plateMargin < insideMargin ? plateMargin : insideMargin;
    insideMargin = topMargin < insideMargin ? topMargin : insideMargin;
    const double dx = x - refX[i], dy = y - refY[i], dz = z - refZ[i];
    const double moved2 = dx * dx + dy * dy + dz * dz;
    maxMoved2 = moved2 > maxMoved2 ? moved2 : maxMoved2;
  }
  const bool bad = !(nonFinite == 0.0) || !(insideMargin > 0.0);
  return {bad ? 1 : 0, maxMoved2 > limit2 ? 1 : 0};
}

// An AVX2 clone (4 doubles a vector; no FMA, so the same bits as the SSE2 default).
[[gnu::target_clones("avx2", "default")]] Ab3RowFlags ab3UpdateRows(const Ab3Rows& u, std::size_t begin,
                                                                    std::size_t end) {
  if (u.mono) return u.ex ? ab3UpdateRowsOf<true, true>(u, begin, end) : ab3UpdateRowsOf<false, true>(u, begin, end);
  return u.ex ? ab3UpdateRowsOf<true, false>(u, begin, end) : ab3UpdateRowsOf<false, false>(u, begin, end);
}

// The arrays of this step's AB3 pass. The history rotates: the new derivative goes into slot 2's
// storage once slot 2 has been read, then slots 1 and 2 swap (no copies). mono: every particle
// alike (WallKernel::mono).
Ab3Rows ab3RowsOf(ParticleState& s, Vec3Array& force, Vec3Array& torque, const NeighbourList& list,
                  const ParticleForces& external, const DemConfig& config, const Ab3Coefficients& ab3, bool mono) {
  Ab3Rows u{};
  u.px = s.position.x.data();
  u.py = s.position.y.data();
  u.pz = s.position.z.data();
  u.vx = s.velocity.x.data();
  u.vy = s.velocity.y.data();
  u.vz = s.velocity.z.data();
  u.wx = s.angularVelocity.x.data();
  u.wy = s.angularVelocity.y.data();
  u.wz = s.angularVelocity.z.data();
  u.v1x = s.vel1.x.data();
  u.v1y = s.vel1.y.data();
  u.v1z = s.vel1.z.data();
  u.v2x = s.vel2.x.data();
  u.v2y = s.vel2.y.data();
  u.v2z = s.vel2.z.data();
  u.a1x = s.accel1.x.data();
  u.a1y = s.accel1.y.data();
  u.a1z = s.accel1.z.data();
  u.a2x = s.accel2.x.data();
  u.a2y = s.accel2.y.data();
  u.a2z = s.accel2.z.data();
  u.b1x = s.alpha1.x.data();
  u.b1y = s.alpha1.y.data();
  u.b1z = s.alpha1.z.data();
  u.b2x = s.alpha2.x.data();
  u.b2y = s.alpha2.y.data();
  u.b2z = s.alpha2.z.data();
  u.fx = force.x.data();
  u.fy = force.y.data();
  u.fz = force.z.data();
  u.tx = torque.x.data();
  u.ty = torque.y.data();
  u.tz = torque.z.data();
  u.im = s.invMass.data();
  u.ii = s.invInertia.data();
  u.rad = s.radius.data();
  // The positions of the list's last build (the list is built with the system, for these rows).
  u.refX = list.builtX().data();
  u.refY = list.builtY().data();
  u.refZ = list.builtZ().data();
  // The external models' force (ExternalForce), added in this pass.
  const bool any = !external.empty();
  u.ex = any ? external.x_N.data() : nullptr;
  u.ey = any ? external.y_N.data() : nullptr;
  u.ez = any ? external.z_N.data() : nullptr;
  u.h = config.timeStep_s;
  u.g = config.gravity_m_s2;
  u.ab3 = ab3;
  u.bedRadius_m = config.bedRadius_m;
  u.height_m = config.domainHeight_m;
  u.rebuildDisplacement2_m2 = list.rebuildDisplacement2_m2();
  u.mono = mono && s.size() > 0;
  if (u.mono) u.monoInvMass = s.invMass[0], u.monoInvInertia = s.invInertia[0], u.monoRadius_m = s.radius[0];
  return u;
}

}  // namespace

DemSystem::DemSystem(const DemConfig& config, ParticleState state, Ordering ordering)
    : config_(config), state_(std::move(state)), list_(config.skin_m), contacts_(config) {
  if (state_.id.size() != state_.size()) throw std::logic_error("ParticleState without ids");
  const bool finite =
      std::all_of(state_.position.x.begin(), state_.position.x.end(), [](double v) { return std::isfinite(v); });
  const bool sort = ordering == Ordering::sortSpatially && finite;
  if (sort) state_.permute(spatialOrder(state_, config_.skin_m));
  force_.resize(state_.size());
  torque_.resize(state_.size());
  contacts_.resize(state_.size());
  list_.build(state_);
  if (sort || state_.pairBlockRows == 0) state_.pairBlockRows = pairBlockRowsFor(list_, state_.size());
  if (sort) state_.sortedAtStep = state_.step;
  verletPrimed_ = config_.integrator == Integrator::velocityVerlet && state_.historyDepth > 0;
}

void DemSystem::sortRowsIfDue() {
  const std::uint64_t every = config_.sortInterval_steps;
  if (every == 0 || state_.step < state_.sortedAtStep + every) return;
  for (const ExternalForce* f : external_)
    if (!f->rowsMayBeReordered()) return;
  const std::size_t n = state_.size();
  const bool finite =
      std::all_of(state_.position.x.begin(), state_.position.x.end(), [](double v) { return std::isfinite(v); });
  if (!finite) return;
  // The tangential springs by particle, to carry over: a pair whose rows swap order keeps the
  // same contact with the spring negated (it is the displacement of i relative to j).
  const auto springs = list_.activeSprings();
  const std::vector<std::uint32_t> order = spatialOrder(state_, config_.skin_m);
  std::vector<std::uint32_t> rowOf(n);
  for (std::size_t k = 0; k < n; ++k) rowOf[order[k]] = static_cast<std::uint32_t>(k);
  state_.permute(order);
  contacts_.permuteRows(order);
  list_.build(state_);
  std::vector<NeighbourList::SavedPair> moved;
  moved.reserve(springs.size());
  for (const auto& p : springs) {
    const std::uint32_t i = rowOf[p.i], j = rowOf[p.j];
    moved.push_back(i < j ? NeighbourList::SavedPair{i, j, p.sx, p.sy, p.sz}
                          : NeighbourList::SavedPair{j, i, -p.sx, -p.sy, -p.sz});
  }
  list_.restoreSprings(moved);
  state_.pairBlockRows = pairBlockRowsFor(list_, n);
  state_.sortedAtStep = state_.step;
  ++rowSorts_;
  rebuildKnown_ = false;  // (force_ and torque_ hold zeros or are cleared before use)
}

void DemSystem::computeForces() {
  const bool ab3 = config_.integrator == Integrator::ab3;
  if (!forcesZero_) {
    for (Vec3Array* a : {&force_, &torque_}) {
      std::fill(a->x.begin(), a->x.end(), 0.0);
      std::fill(a->y.begin(), a->y.end(), 0.0);
      std::fill(a->z.begin(), a->z.end(), 0.0);
    }
  }
  forcesZero_ = false;
  auto t0 = Clock::now();
  gatherExternalForces();
  auto t1 = Clock::now();
  const bool rebuild = rebuildKnown_ ? rebuildDue_ : list_.needsRebuild(state_);
  rebuildKnown_ = false;
  if (rebuild) list_.build(state_);
  timings_.external_s += seconds(t0, t1);
  timings_.neighbour_s += seconds(t1, Clock::now());
  // AB3 with contacts: the walls are in integrateAb3's pass, and so are the pairs themselves
  // where no pair reaches beyond its block (ContactForces::beginPairs): each thread then updates
  // its rows as soon as the blocks that touch them are done, with no barrier between.
  fusedPairs_ = false;
  if (!config_.contacts)
    lastStats_ = {};
  else if (ab3 && contacts_.pairsStayInTheirBlocks(state_, list_)) {
    // A row's walls and update cost about 4 list entries: of the weights 0, 2, 4, 6 and 8, 4 gave
    // the agitated paper bed its best 2-thread rate (docs/results/dem-scaling.md).
    constexpr double c_ab3RowCostInPairs = 4.0;
    contacts_.beginPairs(state_, list_, config_.timeStep_s, force_, torque_, c_ab3RowCostInPairs);
    fusedPairs_ = true;
  } else if (ab3)
    lastStats_ = contacts_.computePairs(state_, list_, config_.timeStep_s, force_, torque_);
  else
    lastStats_ = contacts_.compute(state_, list_, config_.timeStep_s, force_, torque_);
}

void DemSystem::gatherExternalForces() {
  const std::size_t n = state_.size();
  lastExternalForce_N_ = {0.0, 0.0, 0.0};  // (the integrator's pass sums external_N_ into it)
  external_N_ = {};
  for (std::size_t m = 0; m < external_.size(); ++m) {
    const ParticleForces f = external_[m]->forces(state_);
    if (f.x_N.size() != n || f.y_N.size() != n || f.z_N.size() != n)
      throw std::logic_error("ExternalForce::forces: one value per particle is needed");
    if (m == 0) {
      external_N_ = f;
      continue;
    }
    if (m == 1) {  // several models: their sum, in model order, per particle
      externalSum_.resize(n);
      std::copy(external_N_.x_N.begin(), external_N_.x_N.end(), externalSum_.x.begin());
      std::copy(external_N_.y_N.begin(), external_N_.y_N.end(), externalSum_.y.begin());
      std::copy(external_N_.z_N.begin(), external_N_.z_N.end(), externalSum_.z.begin());
      external_N_ = {externalSum_.x, externalSum_.y, externalSum_.z};
    }
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      externalSum_.x[i] += f.x_N[i];
      externalSum_.y[i] += f.y_N[i];
      externalSum_.z[i] += f.z_N[i];
    }
  }
}

// AB3 (docs/physics.md 6.1, 6.4): y_{n+1} = y_n + h (23 f_n - 16 f_{n-1} + 5 f_{n-2}) / 12, with forward
// Euler for the first step and AB2 for the second. v uses the acceleration history, x the
// velocity history, w the angular-acceleration history.
//
// One pass over the particles does everything that is per particle, so that each array streams
// through memory once per step: the wall contacts (on top of the pair and external forces), the
// update, the escape check on the new state and the displacement check for the neighbour list;
// then force_ and torque_ are left as zeros for the next step.
void DemSystem::integrateAb3() {
  ParticleState& s = state_;
  const std::size_t n = s.size();
  const double h = config_.timeStep_s;
  const Ab3Coefficients ab3 = ab3Coefficients(s.historyDepth);
  const bool walls = config_.contacts;
  const WallKernel wall = contacts_.wallKernel(s, h);
  const Ab3Rows u = ab3RowsOf(s, force_, torque_, list_, external_N_, config_, ab3, wall.mono);
  const bool external = !external_N_.empty();
  const double* __restrict ex = u.ex, * __restrict ey = u.ey, * __restrict ez = u.ez;
  std::size_t escaped = n;
  int rebuild = 0;
  // Chunks of rows, small enough to stay in cache between the loops: the walls (scalar, on the
  // few particles near one), the update (SIMD) and the sum of the external force (the force
  // totals, added in chunk order after the pass).
  constexpr std::size_t chunk = c_rowChunk;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  chunkWalls_.assign(chunks, WallTally{});
  chunkExternal_.assign(chunks, Vec{0.0, 0.0, 0.0});
  const bool fused = fusedPairs_;
  double pairPhase_s = 0.0;
#pragma omp parallel if (n >= c_minParallelParticles) reduction(min : escaped) reduction(| : rebuild)
  {
    // This thread's chunks: those that start in its run of pair blocks (fused), else an even share.
    const auto threads = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    std::size_t firstChunk = t * chunks / threads, endChunk = (t + 1) * chunks / threads, startChunk = firstChunk;
    bool deferLast = false;
    if (fused) {
      const auto p0 = Clock::now();
      contacts_.pairsOfThread();
      const auto [rowBegin, rowEnd] = contacts_.rowsOfThread();
      firstChunk = (rowBegin + chunk - 1) / chunk;
      endChunk = (rowEnd + chunk - 1) / chunk;
      if (t == 0) pairPhase_s = seconds(p0, Clock::now());
      // Every chunk waits for the other threads' blocks that reach its rows (waitForRows; for most
      // chunks there are none). The order only saves waiting: first the rows that only this
      // thread's blocks touch, then those the thread below reaches (its blocks there are the last
      // it runs; waiting for them before the whole run left this thread idle), and last a chunk
      // that runs on into the next thread's first block (where the block rows are not a multiple
      // of the chunk), which that thread runs late in its pass. (The chunks' tallies are added in
      // chunk order after the pass: any order gives the same bits.)
      startChunk =
          std::min(endChunk, std::max(firstChunk, (contacts_.firstRowOnlyThisThreadTouches() + chunk - 1) / chunk));
      deferLast = endChunk > startChunk && std::min(n, endChunk * chunk) > rowEnd;
    }
    const std::size_t freeChunks = endChunk - startChunk - (deferLast ? 1 : 0), lowerChunks = startChunk - firstChunk;
    for (std::size_t k = 0; k < endChunk - firstChunk; ++k) {
      const std::size_t c = k < freeChunks                 ? startChunk + k
                            : k < freeChunks + lowerChunks ? firstChunk + (k - freeChunks)
                                                           : endChunk - 1;
      const std::size_t begin = c * chunk, end = std::min(n, begin + chunk);
      if (fused) contacts_.waitForRows(begin, end);
      if (walls) {  // (without contacts there are no pair torques to scale either)
        WallTally tally;
        wall.addRows(s, begin, end, force_, torque_, tally);
        chunkWalls_[c] = tally;
      }
      if (external) {
        Vec sum{0.0, 0.0, 0.0};
        for (std::size_t i = begin; i < end; ++i) sum = {sum.x + ex[i], sum.y + ey[i], sum.z + ez[i]};
        chunkExternal_[c] = sum;
      }
      const auto [bad, moved] = ab3UpdateRows(u, begin, end);
      if (bad) escaped = std::min(escaped, firstEscapedRow(s, config_, begin, end));
      rebuild |= moved;
    }
    if (fused) contacts_.threadDone();
  }
  if (fused) {
    lastStats_ = contacts_.endPairs();
    contacts_.pairSeconds += pairPhase_s;
    timings_.integrate_s -= pairPhase_s;  // (step() times the whole pass as integration)
  }
  finishAb3Pass(escaped, rebuild != 0);
}

// After the AB3 pass: the history slots swap, and the chunks' tallies are added in chunk order.
void DemSystem::finishAb3Pass(std::size_t escaped, bool rebuild) {
  ParticleState& s = state_;
  s.vel1.swap(s.vel2);
  s.accel1.swap(s.accel2);
  s.alpha1.swap(s.alpha2);
  s.historyDepth = std::min(s.historyDepth + 1, 2);
  WallTally wallTotal;
  for (const WallTally& t : chunkWalls_) wallTotal.merge(t);
  for (const Vec& e : chunkExternal_)
    lastExternalForce_N_ = {lastExternalForce_N_.x + e.x, lastExternalForce_N_.y + e.y, lastExternalForce_N_.z + e.z};
  lastStats_.wallContacts = wallTotal.contacts;
  lastStats_.maxOverlapFraction = std::max(lastStats_.maxOverlapFraction, wallTotal.worstOverlapFraction);
  std::copy(std::begin(wallTotal.force_N), std::end(wallTotal.force_N), std::begin(lastStats_.wallForce_N));
  forcesZero_ = true;
  rebuildKnown_ = true;
  rebuildDue_ = rebuild;
  escapedRow_ = escaped;
}

// Velocity Verlet: half kick with a_n (kept in accel1/alpha1), drift, forces, a_{n+1}, half kick.
void DemSystem::kick(double fraction) {
  ParticleState& s = state_;
  const double k = fraction * config_.timeStep_s;
  const std::size_t n = s.size();
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    s.velocity.x[i] += k * s.accel1.x[i];
    s.velocity.y[i] += k * s.accel1.y[i];
    s.velocity.z[i] += k * s.accel1.z[i];
    s.angularVelocity.x[i] += k * s.alpha1.x[i];
    s.angularVelocity.y[i] += k * s.alpha1.y[i];
    s.angularVelocity.z[i] += k * s.alpha1.z[i];
  }
}

void DemSystem::drift() {
  ParticleState& s = state_;
  const double h = config_.timeStep_s;
  const std::size_t n = s.size();
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    s.position.x[i] += h * s.velocity.x[i];
    s.position.y[i] += h * s.velocity.y[i];
    s.position.z[i] += h * s.velocity.z[i];
  }
}

// a = F/m - g z, alpha = T/I into accel1 / alpha1.
void DemSystem::storeAccelerations() {
  ParticleState& s = state_;
  const double g = config_.gravity_m_s2;
  const std::size_t n = s.size();
  if (!external_N_.empty()) {  // the external models' force (ExternalForce)
    const ParticleForces& e = external_N_;
    const Vec sum = chunkedSum(e.x_N, e.y_N, e.z_N);
    lastExternalForce_N_ = {lastExternalForce_N_.x + sum.x, lastExternalForce_N_.y + sum.y,
                            lastExternalForce_N_.z + sum.z};
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      force_.x[i] += e.x_N[i];
      force_.y[i] += e.y_N[i];
      force_.z[i] += e.z_N[i];
    }
  }
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    s.accel1.x[i] = force_.x[i] * s.invMass[i];
    s.accel1.y[i] = force_.y[i] * s.invMass[i];
    s.accel1.z[i] = force_.z[i] * s.invMass[i] - g;
    s.alpha1.x[i] = torque_.x[i] * s.invInertia[i];
    s.alpha1.y[i] = torque_.y[i] * s.invInertia[i];
    s.alpha1.z[i] = torque_.z[i] * s.invInertia[i];
  }
}

void DemSystem::step() {
  const auto ts = Clock::now();
  sortRowsIfDue();
  timings_.neighbour_s += seconds(ts, Clock::now());
  std::size_t escaped = state_.size();
  if (config_.integrator == Integrator::ab3) {
    computeForces();
    const auto t0 = Clock::now();
    integrateAb3();
    escaped = escapedRow_;
    timings_.integrate_s += seconds(t0, Clock::now());
  } else {
    if (!verletPrimed_) {  // a_0 from the initial state
      computeForces();
      storeAccelerations();
      verletPrimed_ = true;
      state_.historyDepth = 1;
    }
    const auto t0 = Clock::now();
    kick(0.5);
    drift();
    timings_.integrate_s += seconds(t0, Clock::now());
    computeForces();
    const auto t1 = Clock::now();
    storeAccelerations();
    kick(0.5);
    timings_.integrate_s += seconds(t1, Clock::now());
  }
  ++state_.step;
  state_.time_s = static_cast<double>(state_.step) * config_.timeStep_s;
  const auto t0 = Clock::now();
  if (config_.integrator != Integrator::ab3) escaped = firstEscapedParticle();
  checkStability(escaped);
  timings_.check_s += seconds(t0, Clock::now());
}

std::size_t DemSystem::firstEscapedParticle() const {
  const std::size_t n = state_.size();
  constexpr std::size_t block = 4096;
  std::size_t bad = n;
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static) reduction(min : bad)
  for (std::size_t b = 0; b < n; b += block)
    bad = std::min(bad, firstEscapedRow(state_, config_, b, std::min(n, b + block)));
  return bad;
}

void DemSystem::checkStability(std::size_t bad) const {
  const ParticleState& s = state_;
  const std::size_t n = s.size();
  if (bad >= n && lastStats_.maxOverlapFraction <= config_.maxOverlapFraction) return;
  const std::string where = "step " + std::to_string(s.step) + " (t = " + formatted("%.6g", s.time_s) + " s)";
  const double dt = config_.timeStep_s;
  // The pair's contact time at the check speed: the resolution the step must give.
  const double r0 = n ? s.radius[0] : 0.0, m0 = n ? s.mass[0] : 0.0;
  const double tc = pairContactTime_s(config_, r0, m0, c_checkImpactSpeed_m_s);
  // Blame the step only where it does not resolve a contact (c_minStepsPerContact); else say so,
  // with the last pass's largest overlap, and point outside the contacts.
  const double stepsPerContact = tc / dt;
  const std::string contact = "contact time at " + formatted("%g", c_checkImpactSpeed_m_s) + " m/s is " +
                              formatted("%.3g", tc) + " s = " + formatted("%.0f", stepsPerContact) + " steps";
  const std::string cause =
      stepsPerContact < c_minStepsPerContact
          ? "likely cause: integration.time_step_s = " + formatted("%.3g", dt) +
                " s too large for the contact stiffness (" + contact + "; keep at least " +
                formatted("%.0f", c_minStepsPerContact) + "), or an initial packing that overlaps"
          : "integration.time_step_s = " + formatted("%.3g", dt) + " s resolves the contacts (" + contact +
                ") and the largest overlap of the last step was " +
                formatted("%.3g", 100 * lastStats_.maxOverlapFraction) +
                " % of a diameter: look for a force from outside the contacts (the gas coupling, an external "
                "force), a non-finite value in the starting state, or an initial packing that overlaps";
  if (bad < n) {
    const double x = s.position.x[bad], y = s.position.y[bad], z = s.position.z[bad];
    bool finite = true;
    for (const Vec3Array* a : {&s.position, &s.velocity, &s.angularVelocity})
      finite = finite && std::isfinite(a->x[bad]) && std::isfinite(a->y[bad]) && std::isfinite(a->z[bad]);
    throw InstabilityError(where + ": particle " + std::to_string(s.id[bad]) +
                           (finite ? " left the domain at (" + formatted("%.4g", x) + ", " + formatted("%.4g", y) +
                                         ", " + formatted("%.4g", z) + ") m"
                                   : " has a non-finite position, velocity or angular velocity") +
                           "; " + cause);
  }
  if (lastStats_.maxOverlapFraction > config_.maxOverlapFraction) {
    const WorstContact wc = findWorstContact(s, list_, config_);
    static const char* wallNames[] = {"the cylinder wall", "the distributor plate", "the lid"};
    const std::string other = wc.j >= 0 ? "particle " + std::to_string(s.id[wc.j]) : wallNames[-1 - wc.j];
    throw InstabilityError(where + ": particle " + std::to_string(s.id[wc.i]) + " overlaps " + other + " by " +
                           formatted("%.3g", 100 * wc.overlapFraction) + " % of its diameter (limit " +
                           formatted("%.3g", 100 * config_.maxOverlapFraction) + " %, contact.max_overlap_fraction); " +
                           cause);
  }
}

DemDiagnostics DemSystem::diagnostics() const {
  const ParticleState& s = state_;
  DemDiagnostics d;
  // Fixed blocks summed in order: independent of the thread count.
  constexpr std::size_t block = 4096;
  const std::size_t n = s.size(), blocks = (n + block - 1) / block;
  std::vector<double> ke(blocks, 0.0), vmax(blocks, 0.0), mass(blocks, 0.0);
  std::vector<Vec> momentum(blocks, Vec{0.0, 0.0, 0.0});
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    double e = 0.0, m = 0.0, mb = 0.0;
    Vec p{0.0, 0.0, 0.0};
    for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i) {
      const double v2 =
          s.velocity.x[i] * s.velocity.x[i] + s.velocity.y[i] * s.velocity.y[i] + s.velocity.z[i] * s.velocity.z[i];
      const double w2 = s.angularVelocity.x[i] * s.angularVelocity.x[i] +
                        s.angularVelocity.y[i] * s.angularVelocity.y[i] +
                        s.angularVelocity.z[i] * s.angularVelocity.z[i];
      e += 0.5 * s.mass[i] * v2 + 0.5 * w2 / s.invInertia[i];
      m = std::max(m, v2);
      mb += s.mass[i];
      p = {p.x + s.mass[i] * s.velocity.x[i], p.y + s.mass[i] * s.velocity.y[i], p.z + s.mass[i] * s.velocity.z[i]};
    }
    ke[b] = e;
    vmax[b] = m;
    mass[b] = mb;
    momentum[b] = p;
  }
  double totalMass_kg = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) {
    d.kineticEnergy_j += ke[b];
    d.maxSpeed_m_s = std::max(d.maxSpeed_m_s, vmax[b]);
    totalMass_kg += mass[b];
    d.momentum_kg_m_s = {d.momentum_kg_m_s.x + momentum[b].x, d.momentum_kg_m_s.y + momentum[b].y,
                         d.momentum_kg_m_s.z + momentum[b].z};
  }
  d.weight_N = totalMass_kg * config_.gravity_m_s2;
  d.maxSpeed_m_s = std::sqrt(d.maxSpeed_m_s);
  d.maxOverlapFraction = lastStats_.maxOverlapFraction;
  d.contactsPerParticle = n ? (2.0 * lastStats_.pairContacts + lastStats_.wallContacts) / n : 0.0;
  d.neighbourBuilds = list_.builds();
  d.rowSorts = rowSorts_;
  d.farPairContacts = lastStats_.farPairContacts;
  return d;
}

}  // namespace fbmr::dem
