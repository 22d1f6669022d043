// (Double4 by value only between inlined functions: GCC's AVX calling-convention note does not apply.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#include "simulate/dem/pair_kernel.h"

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
  if constexpr (sizeof(T) == sizeof(double)) return p[idx[0]];
  else return T{p[idx[0]], p[idx[1]], p[idx[2]], p[idx[3]]};
}

// The results of pairs k .. k + lanes - 1 as records [Fx Fy Fz Tx Ty Tz] (pair_kernel.h). For
// four lanes, in-lane unpacks only and 16-byte stores (no cross-lane shuffles).
template <class T>
[[gnu::always_inline]] inline void storeResults(double* __restrict out, const Vec3<T>& f, const Vec3<T>& t) noexcept {
  if constexpr (sizeof(T) == sizeof(double)) {
    out[0] = f.x; out[1] = f.y; out[2] = f.z; out[3] = t.x; out[4] = t.y; out[5] = t.z;
  } else {
    using Double2 = double __attribute__((vector_size(16)));
    const T xy02 = __builtin_shufflevector(f.x, f.y, 0, 4, 2, 6), xy13 = __builtin_shufflevector(f.x, f.y, 1, 5, 3, 7);
    const T zt02 = __builtin_shufflevector(f.z, t.x, 0, 4, 2, 6), zt13 = __builtin_shufflevector(f.z, t.x, 1, 5, 3, 7);
    const T yz02 = __builtin_shufflevector(t.y, t.z, 0, 4, 2, 6), yz13 = __builtin_shufflevector(t.y, t.z, 1, 5, 3, 7);
    const auto put = [&](int lane, const T& a, const T& b, const T& c, int half) {
      double* r = out + c_pairRecord * lane;
      const Double2 ha = half ? __builtin_shufflevector(a, a, 2, 3) : __builtin_shufflevector(a, a, 0, 1);
      const Double2 hb = half ? __builtin_shufflevector(b, b, 2, 3) : __builtin_shufflevector(b, b, 0, 1);
      const Double2 hc = half ? __builtin_shufflevector(c, c, 2, 3) : __builtin_shufflevector(c, c, 0, 1);
      storeAt(r, ha);
      storeAt(r + 2, hb);
      storeAt(r + 4, hc);
    };
    put(0, xy02, zt02, yz02, 0);
    put(1, xy13, zt13, yz13, 0);
    put(2, xy02, zt02, yz02, 1);
    put(3, xy13, zt13, yz13, 1);
  }
}

// Pairs k .. k + lanes - 1 (lanes = 1 for double, 4 for Double4). worst: the largest overlap (m)
// for mono, else the largest overlap fraction; touchCount: the lanes' count of touching pairs
// (Mask4 lanes are -1 when true, hence the subtraction).
template <class T, bool mono>
[[gnu::always_inline]] inline void evaluateLanes(const PairKernelArgs& a, std::size_t k, T& worst,
                                                 simd::MaskOf<T>& touchCount) noexcept {
  const std::uint32_t *i = a.row + k, *j = a.partner + k;
  const T zero = simd::splat<T>(0.0);
  const T ri = mono ? simd::splat<T>(a.monoRadius_m) : gather<T>(a.radius, i);
  const T rj = mono ? simd::splat<T>(a.monoRadius_m) : gather<T>(a.radius, j);
  const Vec3<T> d{gather<T>(a.px, j) - gather<T>(a.px, i), gather<T>(a.py, j) - gather<T>(a.py, i),
                  gather<T>(a.pz, j) - gather<T>(a.pz, i)};
  const T dist2 = dot(d, d), rsum = ri + rj;
  const simd::MaskOf<T> touch = dist2 < rsum * rsum;
  if constexpr (sizeof(T) != sizeof(double)) {
    // No lane touches (common in an agitated bed): the results are the zeros the selects below
    // would give, without the contact law's roots and divisions.
    const simd::Mask4 none = {0, 0, 0, 0};
    if (std::memcmp(&touch, &none, sizeof touch) == 0) {
      for (double* out : {a.sx, a.sy, a.sz}) storeAt(out + k, zero);
      std::memset(a.result + c_pairRecord * k, 0, c_pairRecord * simd::c_lanes * sizeof(double));
      std::memset(a.touching + k, 0, simd::c_lanes);
      return;
    }
  }
  const T dist = simd::sqrt(dist2);
  // Two centres at the same point: any normal will do; pick +z (tested: no NaN).
  const simd::MaskOf<T> apart = dist > 0.0;
  const T inv = 1.0 / select(apart, dist, simd::splat<T>(1.0));
  const Vec3<T> nrm{select(apart, d.x * inv, zero), select(apart, d.y * inv, zero),
                    select(apart, d.z * inv, simd::splat<T>(1.0))};
  const T delta = select(touch, rsum - dist, zero);
  const T overlap = mono ? delta : delta / (2.0 * select(ri < rj, ri, rj));
  worst = select(overlap > worst, overlap, worst);
  // v_ij = v_i - v_j + (R_i w_i + R_j w_j) x n   (physics.md 2.1)
  const Vec3<T> rw{ri * gather<T>(a.wx, i) + rj * gather<T>(a.wx, j), ri * gather<T>(a.wy, i) + rj * gather<T>(a.wy, j),
                   ri * gather<T>(a.wz, i) + rj * gather<T>(a.wz, j)};
  const Vec3<T> spin = cross(rw, nrm);
  const Vec3<T> vij{gather<T>(a.vx, i) - gather<T>(a.vx, j) + spin.x, gather<T>(a.vy, i) - gather<T>(a.vy, j) + spin.y,
                    gather<T>(a.vz, i) - gather<T>(a.vz, j) + spin.z};
  Vec3<T> spring{loadAt<T>(a.sx + k), loadAt<T>(a.sy + k), loadAt<T>(a.sz + k)};
  ContactResultOf<T> r;
  if constexpr (mono) {
    r = evaluateContact(a.material, a.monoK, delta, nrm, vij, spring, a.dt_s);
  } else {
    const T mi = gather<T>(a.mass, i), mj = gather<T>(a.mass, j);
    const auto kc = pairConstants(a.Estar_pa, a.Gstar_pa, ri * rj / rsum, mi * mj / (mi + mj));
    r = evaluateContact(a.material, kc, delta, nrm, vij, spring, a.dt_s);
  }
  storeAt(a.sx + k, select(touch, spring.x, zero));
  storeAt(a.sy + k, select(touch, spring.y, zero));
  storeAt(a.sz + k, select(touch, spring.z, zero));
  storeResults<T>(a.result + c_pairRecord * k,
                  {select(touch, r.force.x, zero), select(touch, r.force.y, zero), select(touch, r.force.z, zero)},
                  {select(touch, r.nCrossFt.x, zero), select(touch, r.nCrossFt.y, zero),
                   select(touch, r.nCrossFt.z, zero)});
  if constexpr (sizeof(T) == sizeof(double)) {
    a.touching[k] = touch ? 1 : 0;
    touchCount += touch;
  } else {
    for (int l = 0; l < simd::c_lanes; ++l) a.touching[k + l] = touch[l] ? 1 : 0;
    touchCount -= touch;
  }
}

template <bool mono>
[[gnu::always_inline]] inline PairKernelTally pairLoop(const PairKernelArgs& a, std::size_t begin,
                                                       std::size_t end) noexcept {
  Double4 worst4 = simd::splat<Double4>(0.0);
  simd::Mask4 count4 = {0, 0, 0, 0};
  std::size_t k = begin;
  for (; k + simd::c_lanes <= end; k += simd::c_lanes) evaluateLanes<Double4, mono>(a, k, worst4, count4);
  double worst = 0.0;
  bool touchOne = false;
  std::uint64_t contacts = 0;
  for (; k < end; ++k) {  // the last few pairs, one at a time (the same operations)
    evaluateLanes<double, mono>(a, k, worst, touchOne);
    contacts += touchOne ? 1 : 0;
    touchOne = false;
  }
  for (int l = 0; l < simd::c_lanes; ++l) {
    worst = worst4[l] > worst ? worst4[l] : worst;
    contacts += static_cast<std::uint64_t>(count4[l]);
  }
  // Division by a positive constant is monotonic, so max(delta) / (2 r) = max(delta / (2 r)) exactly.
  return {contacts, mono ? worst / (2.0 * a.monoRadius_m) : worst};
}

// One clone per instruction set, picked once at load time (GNU ifunc).
[[gnu::target_clones("avx2", "default")]] PairKernelTally pairLoopMono(const PairKernelArgs& a, std::size_t begin,
                                                                        std::size_t end) noexcept {
  return pairLoop<true>(a, begin, end);
}
[[gnu::target_clones("avx2", "default")]] PairKernelTally pairLoopAnySize(const PairKernelArgs& a,
                                                                           std::size_t begin,
                                                                           std::size_t end) noexcept {
  return pairLoop<false>(a, begin, end);
}

}  // namespace

PairKernelTally evaluatePairs(const PairKernelArgs& args, std::size_t begin, std::size_t end) noexcept {
  return args.mono ? pairLoopMono(args, begin, end) : pairLoopAnySize(args, begin, end);
}

}  // namespace fbmr::dem
