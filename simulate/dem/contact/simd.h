// Four doubles as one value (the GCC / Clang vector extension), so that the pair kernel evaluates
// four pairs per instruction: the function's target lowers it to AVX (one register) or SSE2
// (two). Every operation is the IEEE one of double, lane by lane, so a lane gives the same bits
// as the scalar code. The contact laws are templates over double and Double4; selects replace
// branches (both outcomes computed, one kept).
#pragma once

#include <cmath>
#include <cstdint>

// Every function here is inlined, so passing Double4 by value never crosses a call: GCC's note
// that the AVX calling convention differs from the SSE one does not apply.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace fbmr::simd {

using Double4 = double __attribute__((vector_size(32)));
using Mask4 = std::int64_t __attribute__((vector_size(32)));  // lanes all ones (true) or zero (false)
inline constexpr int c_lanes = 4;

template <class T>
struct Traits;
template <>
struct Traits<double> {
  using Mask = bool;
};
template <>
struct Traits<Double4> {
  using Mask = Mask4;
};
template <class T>
using MaskOf = typename Traits<T>::Mask;

template <class T>
[[gnu::always_inline]] inline T splat(double x) noexcept {
  if constexpr (sizeof(T) == sizeof(double))
    return x;
  else
    return T{x, x, x, x};
}

// A value that is either per lane already (T) or one for every lane (double), as T.
template <class T, class K>
[[gnu::always_inline]] inline T lanes(K x) noexcept {
  if constexpr (sizeof(K) == sizeof(T))
    return x;
  else
    return splat<T>(x);
}

[[gnu::always_inline]] inline double select(bool m, double a, double b) noexcept { return m ? a : b; }
[[gnu::always_inline]] inline Double4 select(Mask4 m, Double4 a, Double4 b) noexcept { return m ? a : b; }

[[gnu::always_inline]] inline double sqrt(double x) noexcept { return std::sqrt(x); }
[[gnu::always_inline]] inline Double4 sqrt(Double4 x) noexcept {
  Double4 r;
  for (int l = 0; l < c_lanes; ++l) r[l] = std::sqrt(x[l]);  // one packed square root
  return r;
}

// x^y lane by lane (std::pow on each lane: the scalar bits).
[[gnu::always_inline]] inline double pow(double x, double y) noexcept { return std::pow(x, y); }
[[gnu::always_inline]] inline Double4 pow(Double4 x, double y) noexcept {
  Double4 r;
  for (int l = 0; l < c_lanes; ++l) r[l] = std::pow(x[l], y);
  return r;
}

// True when every lane of the mask is true.
[[gnu::always_inline]] inline bool all(bool m) noexcept { return m; }
[[gnu::always_inline]] inline bool all(Mask4 m) noexcept {
  return (m[0] & m[1] & m[2] & m[3]) != 0;  // lanes are all ones or zero
}

// (The same select for double as for the lanes, so that -0.0 stays -0.0 in both.)
[[gnu::always_inline]] inline double abs(double x) noexcept { return x < 0.0 ? -x : x; }
[[gnu::always_inline]] inline Double4 abs(Double4 x) noexcept { return x < 0.0 ? -x : x; }

}  // namespace fbmr::simd

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
