// The /diagnostics row a DEM run records at each frame (docs/formats.md, "Recordings"): one table
// of columns, each its name, its unit and how its value is read from the run.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "common/snapshot_file.h"
#include "simulate/dem/dem_system.h"

namespace fbmr {

namespace coupling {
class FluidCoupling;
}

// The axial forces on the particles summed over steps (DemSystem::lastForceTotals), for their
// means over an interval: each frame's, recorded in /diagnostics, and the run's after the settling.
struct AxialForceSums {
  double wall_N[dem::wallCount] = {}, external_N = 0.0;
  std::uint64_t steps = 0;
  void add(const dem::ParticleForceTotals& t) {
    for (int w = 0; w < dem::wallCount; ++w) wall_N[w] += t.wall_N[w].z;
    external_N += t.external_N.z;
    ++steps;
  }
  // NaN over no steps.
  double mean(double sum_N) const { return steps ? sum_N / static_cast<double>(steps) : std::nan(""); }
};

// What one frame's row is read from.
struct FrameDiagnosticsSource {
  const dem::ParticleState& state;
  const dem::DemDiagnostics& dem;      // DemSystem::diagnostics() at the frame
  const AxialForceSums& forces;        // over the steps since the previous frame
  const coupling::FluidCoupling* gas;  // null in a DEM-only run
  double bedRadius_m;
  double stepsPerSecond;  // wall-clock rate since the run (or restart) began
  bool stepped;           // a step of this run precedes the frame
};

// The row: the DEM's columns, then (coupled runs) the gas's, always in the same order. A column a
// step computes (contacts, every gas column but gas_force_z and bed_height) is NaN at a frame no
// step of this run precedes, never a solver's zero or stale value.
std::vector<DiagnosticValue> frameDiagnostics(const FrameDiagnosticsSource& source);

}  // namespace fbmr
