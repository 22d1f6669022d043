// One excitation window, particle by particle (docs/mr-sequence.md, "Integrating the phase"; paper
// eq 7-8): the positions of all N particles arrive one sample at a time; each interval adds its
// exact phase for piecewise-linear motion to three running phases per particle (read axis x,
// phase-encode lobe, flow lobes), the readout instants store the read phase, and the 180° pulse
// sets the slice weight. finishWindow() turns the stored phases into one k-space line per flow
// value: the flow phase is a per-particle constant after the lobes, so
//   K_f[l][j] += sum_i rho_i w_i exp(-i (phi_x,ij + n P_i)) exp(-i f theta_i),  f = -1, 0, +1.
// Particles that jump, or cross the coil's sensitive region, give no signal for the window.
//
// Determinism: per-particle work is independent; the sum over particles is taken in fixed
// blocks of c_blockSize particles, summed in block order, so results do not depend on threads.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "mrsim/kspace.h"
#include "mrsim/sequence.h"

namespace fbmr::mr {

inline constexpr std::size_t c_blockSize = 256;        // particles per block (integration and sums)
inline constexpr std::size_t c_chunkBytes = 2u << 20;  // buffered samples per parallel region (<= 16)

// What a particle did in one window, from the largest squared step and the z range it covered.
enum class WindowFate { contributes, jumped, crossedCoil, outsideCoil };

class WindowIntegrator {
 public:
  WindowIntegrator(const SequenceParams& params, const WindowLayout& layout);

  // Sample s (0..samples-1) of the window: position is 3N interleaved (m). Sample 0 starts the
  // window and needs radius (N, m); velocity (3N, m/s) is used when present (needed if frozen).
  void addSample(int s, std::span<const double> position, std::span<const double> radius,
                 std::span<const double> velocity);
  // After the last sample: adds line l (0..nz-1) of this window to every flow accumulator.
  void finishWindow(int line, KSpace& kspace, AcquisitionStats& stats);

  std::size_t particles() const noexcept { return n_; }
  // Inspection (tests): phases in rad after the window's samples.
  double readPhase(int j, std::size_t i) const noexcept { return readPhase_[static_cast<std::size_t>(j) * n_ + i]; }
  double pePhasePerLine(std::size_t i) const noexcept { return phaseP_[i]; }
  double flowPhase(std::size_t i) const noexcept { return phaseF_[i]; }  // for +G_flow
  double weight(std::size_t i) const noexcept { return weight_[i]; }
  WindowFate fate(std::size_t i) const noexcept;
  bool contributes(std::size_t i) const noexcept { return fate(i) == WindowFate::contributes; }

 private:
  void begin(std::span<const double> position, std::span<const double> radius, std::span<const double> velocity);
  void freeze(std::span<const double> position);
  void flushChunk(const double* samples);  // chunkCount_ samples of 3N, from interval chunkFirst_
  // Particle range [i0, i1) over one interval k; pos is that interval's end sample (3N).
  void integrateInterval(int k, const double* pos, std::size_t i0, std::size_t i1) noexcept;
  void checkInterval(const double* pos, std::size_t i0, std::size_t i1) noexcept;  // no gradient
  void storeReadout(int j, const PhaseWeights& w, const double* pos, std::size_t i0, std::size_t i1) noexcept;
  void blockSums(std::size_t block, int n, double* out) const;
  void countWindow(AcquisitionStats& stats) const;

  const SequenceParams& p_;
  const WindowLayout& layout_;
  std::vector<int> readBegin_;  // readout samples j in [readBegin_[k], readBegin_[k + 1]) lie in interval k
  std::size_t n_ = 0;
  std::vector<double> prevX_, prevY_, prevZ_;  // previous sample; x, z from the isocentre
  std::vector<double> z0_, vz_;                // at excitation (vz_: NaN if the stream had none)
  std::vector<double> phaseX_, phaseP_, phaseF_, rho_, weight_;
  // Largest squared step (m^2), lowest and highest z from the isocentre (m) in the window: kept
  // as doubles so the particle loops vectorise (max/min), judged once in fate().
  std::vector<double> maxStep2_, minZ_, maxZ_;
  std::vector<double> readPhase_;  // [j][i]
  std::vector<double> partial_;    // [block][j][6]
  std::vector<double> chunk_;      // buffered samples, 3N each
  int chunkFirst_ = 0;             // interval of the first buffered sample
  std::size_t chunkCount_ = 0;
  double lastZ_s_ = 0.0;  // time of the last sample seen (for displacement)
};

}  // namespace fbmr::mr
