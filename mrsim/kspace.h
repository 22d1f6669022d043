// The raw acquisition: three k-space accumulators (G_flow = -G, 0, +G), the visits per line, and
// the counts of what each excitation saw (docs/mr-sequence.md, "Flow encoding", "Particles that jump").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fbmr::mr {

inline constexpr int c_flowCount = 3;  // flow index f = 0, 1, 2 <-> G_flow = -G, 0, +G

struct KSpace {
  int nx = 0;  // readout samples j
  int nz = 0;  // phase-encode lines l (step n = l - nz/2)
  std::array<double, c_flowCount> flowGradient_T_m{};
  std::vector<double> re, im;        // [f][l][j], sum over excitations of sum_i rho w e^{-i phi}, m^3
  std::vector<std::int64_t> visits;  // excitations that acquired line l

  KSpace() = default;
  KSpace(int nx_, int nz_, double flowGradient_T_m_);
  std::size_t index(int f, int l, int j) const noexcept { return (static_cast<std::size_t>(f) * nz + l) * nx + j; }
};

// Per-excitation bookkeeping, summed over the acquisition.
struct AcquisitionStats {
  std::uint64_t excitations = 0;
  std::uint64_t particleExcitations = 0;  // particles x excitations seen
  std::uint64_t contributing = 0;         // ... that gave signal
  std::uint64_t droppedJump = 0;          // jumped within the window (periodic re-entry, ...)
  std::uint64_t droppedCoilCrossing = 0;  // entered or left the coil's sensitive region
  std::uint64_t outsideCoil = 0;          // outside the sensitive region all window (no signal)
  std::uint64_t particleIntervals = 0;    // particles x sample intervals integrated
  // Per pixel of the map grid, by the particle's position at excitation (nz * nx):
  std::vector<double> signalWeight;   // sum of rho * w of contributing particles, m^3
  std::vector<double> aliasedWeight;  // ... of those with |v_z| above the encoding limit, m^3

  std::uint64_t dropped() const noexcept { return droppedJump + droppedCoilCrossing; }
};

}  // namespace fbmr::mr
