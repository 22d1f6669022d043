#include "mrsim/reconstruct.h"

#include <fftw3.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/constants.h"

namespace fbmr::mr {

double wrappedPhaseDifference(std::complex<double> a, std::complex<double> b) noexcept {
  return std::arg(a * std::conj(b));
}

double leastSquaresSlope(const double* x, const double* y, int n) noexcept {
  double mx = 0.0, my = 0.0;
  for (int i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxy = 0.0, sxx = 0.0;
  for (int i = 0; i < n; ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

double velocityFromSlope(double slope_rad_T_m, double gamma_rad_s_T, double Delta_s, double delta_s) noexcept {
  return 0.5 * c_pi * slope_rad_T_m / (gamma_rad_s_T * Delta_s * delta_s);
}

Reconstructor::Reconstructor(const SequenceParams& params) : p_(params) {
  const int nx = params.grid.nx, nz = params.grid.nz;
  buffer_ = fftw_malloc(sizeof(fftw_complex) * static_cast<std::size_t>(nx) * nz);
  if (!buffer_) throw std::bad_alloc();
  auto* buf = static_cast<fftw_complex*>(buffer_);
  plan_ = fftw_plan_dft_2d(nz, nx, buf, buf, FFTW_BACKWARD, FFTW_ESTIMATE);
  // I(m, n) = sum S(j, l) exp(+2 pi i [(j - nx/2)(x_m - x_iso)/FOV_x + (l - nz/2)(z_n - z_iso)/FOV_z]).
  // With x_m - x_iso = (m - nx/2) dx + cx FOV_x the cx part is a ramp over j applied before the FFT.
  const double cx = (0.5 * params.grid.pixelX_m - params.isocentreX_m) / params.fovX_m();
  const double cz = ((0.5 * nz + 0.5) * params.grid.pixelZ_m - params.isocentreZ_m) / params.fovZ_m();
  for (int j = 0; j < nx; ++j) rampX_.push_back(std::polar(1.0, 2.0 * c_pi * (j - nx / 2) * cx));
  for (int l = 0; l < nz; ++l) rampZ_.push_back(std::polar(1.0, 2.0 * c_pi * (l - nz / 2) * cz));
}

Reconstructor::~Reconstructor() {
  if (plan_) fftw_destroy_plan(static_cast<fftw_plan>(plan_));
  if (buffer_) fftw_free(buffer_);
}

std::vector<std::complex<double>> Reconstructor::image(const KSpace& k, int f) {
  const int nx = p_.grid.nx, nz = p_.grid.nz;
  auto* buf = static_cast<fftw_complex*>(buffer_);
  const double norm = 1.0 / (static_cast<double>(nx) * nz);
  for (int l = 0; l < nz; ++l) {
    const auto visits = k.visits[static_cast<std::size_t>(l)];
    const double perVisit = visits > 0 ? norm / static_cast<double>(visits) : 0.0;
    const int row = (l + nz / 2) % nz;  // k_z index l - nz/2, wrapped for the FFT
    for (int j = 0; j < nx; ++j) {
      const double w = p_.t2star ? t2starWeight(j, p_.echoIndex(), p_.dwell_s, p_.t2star_s) : 1.0;
      const std::size_t at = k.index(f, l, j);
      const std::complex<double> s = std::complex<double>(k.re[at], k.im[at]) * (w * perVisit) *
                                     rampX_[static_cast<std::size_t>(j)] * rampZ_[static_cast<std::size_t>(l)];
      const int col = (j + nx / 2) % nx;
      buf[row * nx + col][0] = s.real();
      buf[row * nx + col][1] = s.imag();
    }
  }
  fftw_execute(static_cast<fftw_plan>(plan_));
  std::vector<std::complex<double>> out(static_cast<std::size_t>(nx) * nz);
  for (int n = 0; n < nz; ++n)
    for (int m = 0; m < nx; ++m) {
      const int at = ((n + nz / 2) % nz) * nx + (m + nx / 2) % nx;  // pixel offset m - nx/2, wrapped
      out[static_cast<std::size_t>(n) * nx + m] = {buf[at][0], buf[at][1]};
    }
  return out;
}

Reconstruction Reconstructor::run(const KSpace& k, const AcquisitionStats& stats) {
  const auto minus = image(k, 0), zero = image(k, 1), plus = image(k, 2);
  const std::size_t count = zero.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Reconstruction r;
  r.encodingLimit_m_s = p_.encodingLimit_m_s();
  r.magnitude.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    r.magnitude[i] = std::abs(zero[i]);
    r.maxMagnitude = std::max(r.maxMagnitude, r.magnitude[i]);
  }
  for (auto v : k.visits) r.unvisitedLines += v == 0;
  const double G = p_.flowGradient_T_m, threshold = p_.maskThreshold * r.maxMagnitude;
  const double flows[3] = {-G, 0.0, G};
  r.velocity_m_s.assign(count, nan);
  r.phasePlus_rad.assign(count, nan);
  r.phaseMinus_rad.assign(count, nan);
  r.aliasedFraction.assign(count, nan);
  for (std::size_t i = 0; i < count; ++i) {
    const double dPlus = wrappedPhaseDifference(plus[i], zero[i]);
    const double dMinus = wrappedPhaseDifference(zero[i], minus[i]);
    r.phasePlus_rad[i] = dPlus;
    r.phaseMinus_rad[i] = dMinus;
    const bool aliased = i < stats.signalWeight.size() && stats.signalWeight[i] > 0.0 &&
                         stats.aliasedWeight[i] > 0.5 * stats.signalWeight[i];
    if (i < stats.signalWeight.size() && stats.signalWeight[i] > 0.0)
      r.aliasedFraction[i] = stats.aliasedWeight[i] / stats.signalWeight[i];
    if (!(r.magnitude[i] >= threshold) || r.maxMagnitude <= 0.0) continue;
    const double psi[3] = {-dMinus, 0.0, dPlus};  // image phase at G_flow = -G, 0, +G
    const double v = velocityFromSlope(leastSquaresSlope(flows, psi, 3), p_.gamma_rad_s_T, p_.flowSeparation_s,
                                       p_.flowLobeDuration_s);
    r.velocity_m_s[i] = v;
    ++r.definedPixels;
    r.nearLimitPixels += std::abs(v) > p_.encodingWarnFraction * r.encodingLimit_m_s;
    r.aliasedPixels += aliased;
  }
  return r;
}

}  // namespace fbmr::mr
