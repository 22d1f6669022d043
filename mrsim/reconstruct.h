// Reconstruction (docs/mr-sequence.md, "Reconstruction"; paper eq 9-10): T2* weighting along k_x,
// a 2D inverse FFT of each flow accumulator with the shifts that put pixel (m, n) at the shared
// grid's centres, wrap-safe phase differences against the zero-flow image, the least-squares
// slope over the three flow values, the velocity, and the magnitude mask.
#pragma once

#include <complex>
#include <cstdint>
#include <vector>

#include "mrsim/kspace.h"
#include "mrsim/sequence.h"

namespace fbmr::mr {

// Paper eq 9: exp(-|j - j_echo| t_d / T2*), dimensionless; t_d and T2* in s.
inline double t2starWeight(int j, int echoIndex, double dwell_s, double t2star_s) noexcept;

// arg(a conj(b)) in (-pi, pi]: the phase of a relative to b, wrap-safe for |difference| < pi, rad.
double wrappedPhaseDifference(std::complex<double> a, std::complex<double> b) noexcept;

// Least-squares slope of y against x over n points (dy/dx in their units); 0 if x is constant.
double leastSquaresSlope(const double* x, const double* y, int n) noexcept;

// Paper eq 10 with psi = slope * G: v = (pi/2) slope / (gamma Delta delta), m/s; slope in
// rad per (T/m), gamma in rad/(s T), Delta and delta in s.
double velocityFromSlope(double slope_rad_T_m, double gamma_rad_s_T, double Delta_s, double delta_s) noexcept;

struct Reconstruction {
  std::vector<double> magnitude;                      // |I_0| per pixel [n][m], m^3 (slice-weighted volume)
  std::vector<double> velocity_m_s;                   // NaN where masked
  std::vector<double> phasePlus_rad, phaseMinus_rad;  // arg(I+ I0*), arg(I0 I-*)
  std::vector<double> aliasedFraction;                // signal share from |v_z| > limit, by pixel (NaN: none)
  double maxMagnitude = 0.0;
  double encodingLimit_m_s = 0.0;
  std::int64_t definedPixels = 0;
  std::int64_t nearLimitPixels = 0;  // defined, |v| > encoding_warn_fraction * limit
  std::int64_t aliasedPixels = 0;    // defined, more than half the signal from beyond the limit
  std::int64_t unvisitedLines = 0;   // k-space lines no excitation acquired (left at zero)
};

// Owns the FFTW buffer and plan (made once, FFTW_ESTIMATE so the result is reproducible).
class Reconstructor {
 public:
  explicit Reconstructor(const SequenceParams& params);
  ~Reconstructor();
  Reconstructor(const Reconstructor&) = delete;
  Reconstructor& operator=(const Reconstructor&) = delete;

  // Complex image of flow accumulator f, [n][m], normalised per visit so one particle of
  // rho w = 1 m^3 at a pixel centre gives |I| = 1 there.
  std::vector<std::complex<double>> image(const KSpace& kspace, int f);
  Reconstruction run(const KSpace& kspace, const AcquisitionStats& stats);

 private:
  const SequenceParams& p_;
  void* buffer_ = nullptr;                           // fftw_complex[nz * nx]
  void* plan_ = nullptr;                             // fftw_plan
  std::vector<std::complex<double>> rampX_, rampZ_;  // half-pixel and isocentre shifts
};

inline double t2starWeight(int j, int echoIndex, double dwell_s, double t2star_s) noexcept {
  const int d = j > echoIndex ? j - echoIndex : echoIndex - j;
  return std::exp(-d * dwell_s / t2star_s);
}

}  // namespace fbmr::mr
