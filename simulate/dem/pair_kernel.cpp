// (Double4 by value only between inlined functions: GCC's AVX calling-convention note does not apply.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#include "simulate/dem/pair_kernel.h"

#include <algorithm>
#include <cstring>

namespace fbmr::dem {

namespace {

using simd::Double4;
using simd::select;

// Loads of one pair (double) or four consecutive pairs (Double4): by pair index k, or through the
// pairs' particle indices idx[0..lanes).
template <class T>
[[gnu::always_inline]] inline T loadAt(const double* p) noexcept {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
[[gnu::always_inline]] inline void storeAt(double* p, T v) noexcept {
  std::memcpy(p, &v, sizeof v);
}
template <class T>
[[gnu::always_inline]] inline T gather(const double* __restrict p, const std::uint32_t* idx) noexcept {
  if constexpr (sizeof(T) == sizeof(double))
    return p[idx[0]];
  else
    return T{p[idx[0]], p[idx[1]], p[idx[2]], p[idx[3]]};
}

// Adds the results of pairs (i[l], j[l]), l = 0 .. lanes-1, to their particles, lane by lane in
// pair order: F to i, -F to j, n x F_t to both; a pair with j >= jLimit goes to `far` instead.
template <class T>
[[gnu::always_inline]] inline void addResults(const PairKernelArgs& a, const std::uint32_t* i, const std::uint32_t* j,
                                              const Vec3<T>& f, const Vec3<T>& t, std::uint32_t jLimit,
                                              std::vector<FarPair>& far) {
  constexpr int lanes = sizeof(T) / sizeof(double);
  for (int l = 0; l < lanes; ++l) {
    double fx, fy, fz, tx, ty, tz;
    if constexpr (lanes == 1) {
      fx = f.x;
      fy = f.y;
      fz = f.z;
      tx = t.x;
      ty = t.y;
      tz = t.z;
    } else {
      fx = f.x[l];
      fy = f.y[l];
      fz = f.z[l];
      tx = t.x[l];
      ty = t.y[l];
      tz = t.z[l];
    }
    const std::uint32_t pi = i[l], pj = j[l];
    if (pj >= jLimit) [[unlikely]] {
      far.push_back({pi, pj, fx, fy, fz, tx, ty, tz});
      continue;
    }
    a.fx[pi] += fx;
    a.fy[pi] += fy;
    a.fz[pi] += fz;
    a.tx[pi] += tx;
    a.ty[pi] += ty;
    a.tz[pi] += tz;
    a.fx[pj] -= fx;
    a.fy[pj] -= fy;
    a.fz[pj] -= fz;
    a.tx[pj] += tx;
    a.ty[pj] += ty;
    a.tz[pj] += tz;
  }
}

// Centre distance vector j - i (m) and radius sum (m) of pairs whose particles are i[..], j[..].
template <class T, bool mono>
[[gnu::always_inline]] inline void geometry(const PairKernelArgs& a, const std::uint32_t* i, const std::uint32_t* j,
                                            Vec3<T>& d, T& ri, T& rj) noexcept {
  ri = mono ? simd::splat<T>(a.monoRadius_m) : gather<T>(a.radius, i);
  rj = mono ? simd::splat<T>(a.monoRadius_m) : gather<T>(a.radius, j);
  d = {gather<T>(a.px, j) - gather<T>(a.px, i), gather<T>(a.py, j) - gather<T>(a.py, i),
       gather<T>(a.pz, j) - gather<T>(a.pz, i)};
}

// Screening of pairs k .. k + lanes - 1: a pair that does not touch forgets its spring and adds
// nothing; the touching ones are appended to list (pair indices, ascending) for the contact law.
// Every lane's spring is stored, kept or zeroed by a select: no branch on which lanes touch.
template <class T, bool mono>
[[gnu::always_inline]] inline void screenLanes(const PairKernelArgs& a, std::size_t k, std::uint32_t* list,
                                               std::size_t& count) noexcept {
  Vec3<T> d;
  T ri, rj;
  geometry<T, mono>(a, a.row + k, a.partner + k, d, ri, rj);
  const T dist2 = dot(d, d), rsum = ri + rj;
  const simd::MaskOf<T> touch = dist2 < rsum * rsum;
  const T zero = simd::splat<T>(0.0);
  storeAt(a.sx + k, select(touch, loadAt<T>(a.sx + k), zero));
  storeAt(a.sy + k, select(touch, loadAt<T>(a.sy + k), zero));
  storeAt(a.sz + k, select(touch, loadAt<T>(a.sz + k), zero));
  if constexpr (sizeof(T) == sizeof(double)) {
    list[count] = static_cast<std::uint32_t>(k);
    count += touch ? 1 : 0;
  } else {
    for (int l = 0; l < simd::c_lanes; ++l) {  // (branch-free append)
      list[count] = static_cast<std::uint32_t>(k + l);
      count += touch[l] ? 1 : 0;
    }
  }
}

// The contact law on touching pairs ks[0..lanes) (lanes = 1 for double, 4 for Double4). worst:
// the largest overlap (m) for mono, else the largest overlap fraction. Each lane is one pair, on
// its own: the bits of a pair do not depend on which lane or which other pairs it shares with.
template <class T, bool mono, class Law>
[[gnu::always_inline]] inline void evaluateLanes(const PairKernelArgs& a, const std::uint32_t* ks, T& worst,
                                                 std::uint32_t jLimit, std::vector<FarPair>& far) {
  constexpr int lanes = sizeof(T) / sizeof(double);
  std::uint32_t i[lanes], j[lanes];
  for (int l = 0; l < lanes; ++l) {
    i[l] = a.row[ks[l]];
    j[l] = a.partner[ks[l]];
  }
  const T zero = simd::splat<T>(0.0);
  Vec3<T> d;
  T ri, rj;
  geometry<T, mono>(a, i, j, d, ri, rj);
  const T dist2 = dot(d, d), rsum = ri + rj;
  const T dist = simd::sqrt(dist2);
  // Two centres at the same point: any normal will do; pick +z (tested: no NaN).
  const simd::MaskOf<T> apart = dist > 0.0;
  const T inv = 1.0 / select(apart, dist, simd::splat<T>(1.0));
  const Vec3<T> nrm{select(apart, d.x * inv, zero), select(apart, d.y * inv, zero),
                    select(apart, d.z * inv, simd::splat<T>(1.0))};
  const T delta = rsum - dist;
  const T overlap = mono ? delta : delta / (2.0 * select(ri < rj, ri, rj));
  worst = select(overlap > worst, overlap, worst);
  // v_ij = v_i - v_j + (R_i w_i + R_j w_j) x n   (docs/physics.md 2.1)
  const Vec3<T> rw{ri * gather<T>(a.wx, i) + rj * gather<T>(a.wx, j), ri * gather<T>(a.wy, i) + rj * gather<T>(a.wy, j),
                   ri * gather<T>(a.wz, i) + rj * gather<T>(a.wz, j)};
  const Vec3<T> spin = cross(rw, nrm);
  const Vec3<T> vij{gather<T>(a.vx, i) - gather<T>(a.vx, j) + spin.x, gather<T>(a.vy, i) - gather<T>(a.vy, j) + spin.y,
                    gather<T>(a.vz, i) - gather<T>(a.vz, j) + spin.z};
  Vec3<T> spring{gather<T>(a.sx, ks), gather<T>(a.sy, ks), gather<T>(a.sz, ks)};
  ContactResultOf<T> r;
  if constexpr (mono) {
    r = evaluateContact<Law>(a.material, a.monoK, delta, nrm, vij, spring, a.dt_s);
  } else {
    const T mi = gather<T>(a.mass, i), mj = gather<T>(a.mass, j);
    const auto kc = Law::pairConstants(a.material, a.Estar_pa, a.Gstar_pa, ri * rj / rsum, mi * mj / (mi + mj));
    r = evaluateContact<Law>(a.material, kc, delta, nrm, vij, spring, a.dt_s);
  }
  for (int l = 0; l < lanes; ++l) {
    if constexpr (lanes == 1) {
      a.sx[ks[0]] = spring.x;
      a.sy[ks[0]] = spring.y;
      a.sz[ks[0]] = spring.z;
    } else {
      a.sx[ks[l]] = spring.x[l];
      a.sy[ks[l]] = spring.y[l];
      a.sz[ks[l]] = spring.z[l];
    }
  }
  addResults<T>(a, i, j, r.force, r.nCrossFt, jLimit, far);
}

template <bool mono, class Law>
[[gnu::always_inline]] inline PairKernelTally pairLoop(const PairKernelArgs& a, std::size_t begin, std::size_t end,
                                                       std::uint32_t jLimit, std::vector<FarPair>& far) {
  // Chunks of pairs: screen every pair (positions only), then run the contact law, four at a
  // time, on the touching ones alone (in an agitated bed a small fraction of the list).
  constexpr std::size_t chunk = 512;
  std::uint32_t list[chunk];
  Double4 worst4 = simd::splat<Double4>(0.0);
  double worst = 0.0;
  std::uint64_t contacts = 0;
  for (std::size_t c = begin; c < end; c += chunk) {
    const std::size_t last = std::min(end, c + chunk);
    std::size_t count = 0, k = c;
    for (; k + simd::c_lanes <= last; k += simd::c_lanes) screenLanes<Double4, mono>(a, k, list, count);
    for (; k < last; ++k) screenLanes<double, mono>(a, k, list, count);  // (the same operations)
    std::size_t t = 0;
    for (; t + simd::c_lanes <= count; t += simd::c_lanes)
      evaluateLanes<Double4, mono, Law>(a, list + t, worst4, jLimit, far);
    for (; t < count; ++t) evaluateLanes<double, mono, Law>(a, list + t, worst, jLimit, far);
    contacts += count;
  }
  for (int l = 0; l < simd::c_lanes; ++l) worst = worst4[l] > worst ? worst4[l] : worst;
  // Division by a positive constant is monotonic, so max(delta) / (2 r) = max(delta / (2 r)) exactly.
  return {contacts, mono ? worst / (2.0 * a.monoRadius_m) : worst};
}

// One clone per instruction set, picked once at load time (GNU ifunc); each holds the loop of
// every contact law (contact/contact_laws.h), chosen once per call. The law's lambda must be
// inlined into the clone: a lambda compiled on its own gets the default target (SSE2), however
// the clone that calls it was compiled.
[[gnu::target_clones("avx2", "default")]] PairKernelTally pairLoopMono(const PairKernelArgs& a, std::size_t begin,
                                                                       std::size_t end, std::uint32_t jLimit,
                                                                       std::vector<FarPair>& far) {
  return withContactLaw(
      a.material.law, [&](auto law) __attribute__((always_inline)) {
        return pairLoop<true, decltype(law)>(a, begin, end, jLimit, far);
      });
}
[[gnu::target_clones("avx2", "default")]] PairKernelTally pairLoopAnySize(const PairKernelArgs& a, std::size_t begin,
                                                                          std::size_t end, std::uint32_t jLimit,
                                                                          std::vector<FarPair>& far) {
  return withContactLaw(
      a.material.law, [&](auto law) __attribute__((always_inline)) {
        return pairLoop<false, decltype(law)>(a, begin, end, jLimit, far);
      });
}

}  // namespace

PairKernelTally evaluatePairs(const PairKernelArgs& args, std::size_t begin, std::size_t end, std::uint32_t jLimit,
                              std::vector<FarPair>& far) {
  return args.mono ? pairLoopMono(args, begin, end, jLimit, far) : pairLoopAnySize(args, begin, end, jLimit, far);
}

}  // namespace fbmr::dem
