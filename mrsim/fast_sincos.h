// A branch-free sine and cosine that compilers vectorise inside `#pragma omp simd` loops, for the
// 64 readout samples of every particle in every excitation (the hot loop of mrsim).
//
// Cody-Waite reduction by pi/2 in three parts (exact products for |q| < 2^20, i.e. |x| < 1.6e6 rad),
// then the fdlibm kernel polynomials on [-pi/4, pi/4] (error < 1 ulp each), then the quadrant is
// applied with bit operations. Absolute error below 4e-16 for |x| < 1e4 rad (tested against libm).
#pragma once

#include <bit>
#include <cstdint>

namespace fbmr::mr {

// sin(x) and cos(x), x in rad, |x| < 1e6.
inline void fastSinCos(double x, double& sinOut, double& cosOut) noexcept {
  constexpr double twoOverPi = 6.36619772367581382433e-01;
  constexpr double pio2a = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double pio2b = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double pio2c = 2.02226624871116645580e-21;  // the rest
  constexpr double roundMagic = 6755399441055744.0;     // 1.5 * 2^52: adding it rounds to an integer
  const double shifted = x * twoOverPi + roundMagic;
  const double q = shifted - roundMagic;                                 // nearest integer to x / (pi/2)
  const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(shifted);  // low bits: q mod 4
  const double r = ((x - q * pio2a) - q * pio2b) - q * pio2c;            // in [-pi/4, pi/4]
  const double z = r * r;
  const double s = r + r * z *
                           (-1.66666666666666324348e-01 +
                            z * (8.33333333332248946124e-03 +
                                 z * (-1.98412698298579493134e-04 +
                                      z * (2.75573137070700676789e-06 +
                                           z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  const double c = 1.0 - 0.5 * z +
                   z * z *
                       (4.16666666666666019037e-02 +
                        z * (-1.38888888888741095749e-03 +
                             z * (2.48015872894767294178e-05 +
                                  z * (-2.75573143513906633035e-07 +
                                       z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s) for q mod 4 = 0, 1, 2, 3.
  const std::uint64_t swap = 0 - (quadrant & 1u);  // all ones for odd quadrants
  const std::uint64_t sBits = std::bit_cast<std::uint64_t>(s), cBits = std::bit_cast<std::uint64_t>(c);
  const std::uint64_t sinBits = (sBits & ~swap) | (cBits & swap);
  const std::uint64_t cosBits = (cBits & ~swap) | (sBits & swap);
  const std::uint64_t sinSign = (quadrant & 2u) << 62;
  const std::uint64_t cosSign = ((quadrant + 1u) & 2u) << 62;
  sinOut = std::bit_cast<double>(sinBits ^ sinSign);
  cosOut = std::bit_cast<double>(cosBits ^ cosSign);
}

}  // namespace fbmr::mr
