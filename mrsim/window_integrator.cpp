#include "mrsim/window_integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "mrsim/fast_sincos.h"
#include "mrsim/slice.h"

namespace fbmr::mr {

WindowIntegrator::WindowIntegrator(const SequenceParams& params, const WindowLayout& layout)
    : p_(params), layout_(layout) {
  const int intervals = layout.samples - 1;
  readBegin_.assign(static_cast<std::size_t>(intervals) + 1, 0);
  // readInterval is non-decreasing in j: count per interval, then prefix sums.
  for (int k = 0, j = 0; k <= intervals; ++k) {
    readBegin_[static_cast<std::size_t>(k)] = j;
    while (j < params.grid.nx && layout.readInterval[static_cast<std::size_t>(j)] == k) ++j;
  }
}

void WindowIntegrator::begin(std::span<const double> position, std::span<const double> radius,
                             std::span<const double> velocity) {
  n_ = position.size() / 3;
  if (radius.size() != n_)
    throw ProtocolError("mr window sample 0 carries " + std::to_string(radius.size()) + " radii for " +
                        std::to_string(n_) + " particles (radius is needed for the signal density)");
  for (auto* v : {&prevX_, &prevY_, &prevZ_, &z0_, &vz_, &phaseX_, &phaseP_, &phaseF_, &rho_, &weight_, &maxStep2_})
    v->assign(n_, 0.0);
  minZ_.resize(n_);
  maxZ_.resize(n_);
  readPhase_.assign(static_cast<std::size_t>(p_.grid.nx) * n_, 0.0);
  const bool hasVelocity = velocity.size() == 3 * n_;
  for (std::size_t i = 0; i < n_; ++i) {
    const double z = position[3 * i + 2];
    prevX_[i] = position[3 * i] - p_.isocentreX_m;
    prevY_[i] = position[3 * i + 1];
    prevZ_[i] = z - p_.isocentreZ_m;
    z0_[i] = z;
    vz_[i] = hasVelocity ? velocity[3 * i + 2] : std::numeric_limits<double>::quiet_NaN();
    rho_[i] = signalDensity(radius[i]);
    minZ_[i] = maxZ_[i] = prevZ_[i];
  }
  lastZ_s_ = 0.0;
  if (p_.motion == Motion::frozen) {
    if (!hasVelocity)
      throw ProtocolError("mr window sample 0 carries no velocities (needed when mr.motion_during_sequence = false)");
    freeze(position);
  }
}

// Frozen motion: r(t) = r0 + v t for the flow phase, r0 for imaging (docs/mr-sequence.md, "Effects").
void WindowIntegrator::freeze(std::span<const double> position) {
  for (std::size_t i = 0; i < n_; ++i) {
    phaseP_[i] = layout_.pePhasePerZ * prevZ_[i];
    phaseF_[i] = layout_.flowPhasePerZ * prevZ_[i] + layout_.flowPhasePerVz * vz_[i];
    weight_[i] = rho_[i] * sliceWeight(p_, position[3 * i + 1]);
  }
  for (int j = 0; j < p_.grid.nx; ++j) {
    double* out = &readPhase_[static_cast<std::size_t>(j) * n_];
    const double perX = layout_.readPhasePerX[static_cast<std::size_t>(j)];
    for (std::size_t i = 0; i < n_; ++i) out[i] = perX * prevX_[i];
  }
}

void WindowIntegrator::addSample(int s, std::span<const double> position, std::span<const double> radius,
                                 std::span<const double> velocity) {
  if (s == 0) {
    begin(position, radius, velocity);
    chunkFirst_ = 0;
    chunkCount_ = 0;
    return;
  }
  if (position.size() != 3 * n_)
    throw ProtocolError("mr sample " + std::to_string(s) + " carries " + std::to_string(position.size() / 3) +
                        " particles, the window started with " + std::to_string(n_));
  lastZ_s_ = s * layout_.h_s;
  if (p_.motion == Motion::frozen) return;
  // Integrate a few samples per parallel region, particle block by particle block, so the
  // fork-join cost is shared; as many as fit c_chunkBytes, so they are read back from cache.
  // When only one fits, the message itself is integrated, without a copy.
  const std::size_t bytesPerSample = 3 * n_ * sizeof(double);
  const std::size_t chunkSamples =
      std::clamp<std::size_t>(c_chunkBytes / std::max<std::size_t>(bytesPerSample, 1), 1, 16);
  if (chunkCount_ == 0) chunkFirst_ = s - 1;  // interval from sample s-1 to s
  if (chunkSamples == 1) {
    chunkCount_ = 1;
    flushChunk(position.data());
    return;
  }
  chunk_.resize(chunkSamples * 3 * n_);
  std::copy(position.begin(), position.end(), chunk_.begin() + static_cast<std::ptrdiff_t>(chunkCount_ * 3 * n_));
  if (++chunkCount_ == chunkSamples || s == layout_.samples - 1) flushChunk(chunk_.data());
}

void WindowIntegrator::flushChunk(const double* samples) {
  const auto blocks = static_cast<std::int64_t>((n_ + c_blockSize - 1) / c_blockSize);
#pragma omp parallel for schedule(static) if (blocks > 1)
  for (std::int64_t b = 0; b < blocks; ++b) {
    const std::size_t i0 = static_cast<std::size_t>(b) * c_blockSize, i1 = std::min(n_, i0 + c_blockSize);
    for (std::size_t c = 0; c < chunkCount_; ++c) {
      const int k = chunkFirst_ + static_cast<int>(c);
      const double* pos = samples + c * 3 * n_;
      for (int j = readBegin_[static_cast<std::size_t>(k)]; j < readBegin_[static_cast<std::size_t>(k) + 1]; ++j)
        storeReadout(j, layout_.readPartial[static_cast<std::size_t>(j)], pos, i0, i1);
      if (k == layout_.sliceInterval)
        for (std::size_t i = i0; i < i1; ++i)
          weight_[i] = rho_[i] * sliceWeight(p_, lerp(prevY_[i], pos[3 * i + 1], layout_.sliceFraction));
      if (layout_.active[static_cast<std::size_t>(k)])
        integrateInterval(k, pos, i0, i1);
      else
        checkInterval(pos, i0, i1);
    }
  }
  chunkCount_ = 0;
}

// phi_x(t_j) = phi_x(t_a) + x_a alpha' + x_b beta' with the partial weights of [t_a, t_j].
void WindowIntegrator::storeReadout(int j, const PhaseWeights& w, const double* pos, std::size_t i0,
                                    std::size_t i1) noexcept {
  double* out = &readPhase_[static_cast<std::size_t>(j) * n_];
  const double isoX = p_.isocentreX_m;
  const double *fx = phaseX_.data(), *px = prevX_.data();
#pragma omp simd
  for (std::size_t i = i0; i < i1; ++i) out[i] = fx[i] + px[i] * w.alpha + (pos[3 * i] - isoX) * w.beta;
}

// An interval with no gradient on any axis: only the jump and coil bookkeeping, and the move.
void WindowIntegrator::checkInterval(const double* pos, std::size_t i0, std::size_t i1) noexcept {
  const double isoX = p_.isocentreX_m, isoZ = p_.isocentreZ_m;
  double *px = prevX_.data(), *py = prevY_.data(), *pz = prevZ_.data();
  double *ms = maxStep2_.data(), *lo = minZ_.data(), *hi = maxZ_.data();
#pragma omp simd
  for (std::size_t i = i0; i < i1; ++i) {
    const double xb = pos[3 * i] - isoX, yb = pos[3 * i + 1], zb = pos[3 * i + 2] - isoZ;
    const double dx = xb - px[i], dy = yb - py[i], dz = zb - pz[i];
    const double d2 = dx * dx + dy * dy + dz * dz;
    ms[i] = d2 > ms[i] ? d2 : ms[i];
    lo[i] = zb < lo[i] ? zb : lo[i];
    hi[i] = zb > hi[i] ? zb : hi[i];
    px[i] = xb;
    py[i] = yb;
    pz[i] = zb;
  }
}

// One interval [t_k, t_k+1] for particles [i0, i1): jump and coil bookkeeping, then each component
// adds r_a alpha + r_b beta (exact for linear motion, docs/mr-sequence.md "Integrating the phase").
void WindowIntegrator::integrateInterval(int k, const double* pos, std::size_t i0, std::size_t i1) noexcept {
  const auto kk = static_cast<std::size_t>(k);
  const PhaseWeights wx = layout_.x[kk], wp = layout_.pe[kk], wf = layout_.flow[kk];
  const double isoX = p_.isocentreX_m, isoZ = p_.isocentreZ_m;
  double *px = prevX_.data(), *py = prevY_.data(), *pz = prevZ_.data();
  double *fx = phaseX_.data(), *fp = phaseP_.data(), *ff = phaseF_.data();
  double *ms = maxStep2_.data(), *lo = minZ_.data(), *hi = maxZ_.data();
#pragma omp simd
  for (std::size_t i = i0; i < i1; ++i) {
    const double xb = pos[3 * i] - isoX, yb = pos[3 * i + 1], zb = pos[3 * i + 2] - isoZ;
    const double xa = px[i], ya = py[i], za = pz[i];
    const double dx = xb - xa, dy = yb - ya, dz = zb - za;
    const double d2 = dx * dx + dy * dy + dz * dz;
    ms[i] = d2 > ms[i] ? d2 : ms[i];
    lo[i] = zb < lo[i] ? zb : lo[i];
    hi[i] = zb > hi[i] ? zb : hi[i];
    fx[i] += xa * wx.alpha + xb * wx.beta;
    fp[i] += za * wp.alpha + zb * wp.beta;
    ff[i] += za * wf.alpha + zb * wf.beta;
    px[i] = xb;
    py[i] = yb;
    pz[i] = zb;
  }
}

// Sums of one block over its particles, per readout sample j: the six real sums from which the
// three flow values follow (see finishWindow). out: [j][6].
void WindowIntegrator::blockSums(std::size_t block, int n, double* out) const {
  const std::size_t i0 = block * c_blockSize, len = std::min(c_blockSize, n_ - i0);
  double q[c_blockSize], ct[c_blockSize], st[c_blockSize], pn[c_blockSize];
  for (std::size_t i = 0; i < len; ++i) {
    q[i] = contributes(i0 + i) ? weight_[i0 + i] : 0.0;
    fastSinCos(phaseF_[i0 + i], st[i], ct[i]);
    pn[i] = n * phaseP_[i0 + i];
  }
  for (int j = 0; j < p_.grid.nx; ++j) {
    const double* ph = &readPhase_[static_cast<std::size_t>(j) * n_ + i0];
    double sr = 0, si = 0, sx = 0, sy = 0, sz = 0, sw = 0;
#pragma omp simd reduction(+ : sr, si, sx, sy, sz, sw)
    for (std::size_t i = 0; i < len; ++i) {
      double s, c;
      fastSinCos(ph[i] + pn[i], s, c);
      const double ar = q[i] * c, ai = -q[i] * s;  // rho w e^{-i phi}
      sr += ar;
      si += ai;
      sx += ar * ct[i];
      sy += ai * st[i];
      sz += ai * ct[i];
      sw += ar * st[i];
    }
    double* o = out + 6 * j;
    o[0] = sr, o[1] = si, o[2] = sx, o[3] = sy, o[4] = sz, o[5] = sw;
  }
}

// A jump is a step longer than mr.jump_speed_m_s * h; the coil region is [coil_z_min, coil_z_max].
WindowFate WindowIntegrator::fate(std::size_t i) const noexcept {
  const double maxStep = p_.jumpSpeed_m_s * layout_.h_s;
  const double zLo = p_.coilZMin_m - p_.isocentreZ_m, zHi = p_.coilZMax_m - p_.isocentreZ_m;
  const bool allInside = minZ_[i] >= zLo && maxZ_[i] <= zHi;
  const bool allOutside = maxZ_[i] < zLo || minZ_[i] > zHi;
  if (allOutside) return WindowFate::outsideCoil;
  if (maxStep2_[i] > maxStep * maxStep) return WindowFate::jumped;
  return allInside ? WindowFate::contributes : WindowFate::crossedCoil;
}

void WindowIntegrator::finishWindow(int line, KSpace& kspace, AcquisitionStats& stats) {
  const int nx = p_.grid.nx, n = line - p_.grid.nz / 2;
  const std::size_t blocks = (n_ + c_blockSize - 1) / c_blockSize;
  partial_.assign(blocks * 6 * static_cast<std::size_t>(nx), 0.0);
  const auto nb = static_cast<std::int64_t>(blocks);
#pragma omp parallel for schedule(static) if (nb > 1)
  for (std::int64_t b = 0; b < nb; ++b)
    blockSums(static_cast<std::size_t>(b), n, &partial_[static_cast<std::size_t>(b) * 6 * nx]);
  for (int j = 0; j < nx; ++j) {
    double s[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t b = 0; b < blocks; ++b)
      for (int c = 0; c < 6; ++c) s[c] += partial_[(b * nx + j) * 6 + c];
    // A = rho w e^{-i phi}; A e^{-i theta} (+G) = (X + Y, Z - W), A e^{+i theta} (-G) = (X - Y, Z + W)
    const double re[3] = {s[2] - s[3], s[0], s[2] + s[3]};
    const double im[3] = {s[4] + s[5], s[1], s[4] - s[5]};
    for (int f = 0; f < c_flowCount; ++f) {
      kspace.re[kspace.index(f, line, j)] += re[f];
      kspace.im[kspace.index(f, line, j)] += im[f];
    }
  }
  ++kspace.visits[static_cast<std::size_t>(line)];
  countWindow(stats);
}

void WindowIntegrator::countWindow(AcquisitionStats& stats) const {
  const MapGrid& g = p_.grid;
  const double limit = p_.encodingLimit_m_s();
  if (stats.signalWeight.size() != g.pixelCount()) {
    stats.signalWeight.assign(g.pixelCount(), 0.0);
    stats.aliasedWeight.assign(g.pixelCount(), 0.0);
  }
  ++stats.excitations;
  stats.particleExcitations += n_;
  stats.particleIntervals += n_ * static_cast<std::uint64_t>(layout_.samples - 1);
  for (std::size_t i = 0; i < n_; ++i) {
    switch (fate(i)) {
      case WindowFate::outsideCoil:
        ++stats.outsideCoil;
        continue;
      case WindowFate::jumped:
        ++stats.droppedJump;
        continue;
      case WindowFate::crossedCoil:
        ++stats.droppedCoilCrossing;
        continue;
      case WindowFate::contributes:
        ++stats.contributing;
        break;
    }
    // Pixel by the last sample (frozen: the excitation position).
    const std::int64_t pixel = g.pixelOf(prevX_[i] + p_.isocentreX_m, prevZ_[i] + p_.isocentreZ_m);
    if (pixel < 0) continue;
    const double vz = std::isnan(vz_[i]) ? (prevZ_[i] + p_.isocentreZ_m - z0_[i]) / lastZ_s_ : vz_[i];
    stats.signalWeight[static_cast<std::size_t>(pixel)] += weight_[i];
    if (std::abs(vz) > limit) stats.aliasedWeight[static_cast<std::size_t>(pixel)] += weight_[i];
  }
}

}  // namespace fbmr::mr
