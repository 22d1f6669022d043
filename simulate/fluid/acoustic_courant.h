// The gas step's acoustic Courant number (docs/physics.md 6.3, hazard 16), (|u| + c_T) dt / d_min
// with d_min the shortest centroid-to-centroid distance of the grid: FluidCoupling checks it at
// start-up with the inlet's velocity, and after every gas step with the gas's own fastest cell,
// where a gas that speeds up beyond what its step resolves (a jet through a dense bed, a blow-up
// under way) would otherwise end in NaN.
#pragma once

#include "simulate/fluid/cylindrical_grid.h"
#include "simulate/fluid/gas_solver.h"

namespace fbmr::fluid {

inline constexpr double c_maxAcousticCourant = 0.3;

// Throws InstabilityError if the last gas step's Courant number (GasDiagnostics, from the state it
// started from) exceeds c_maxAcousticCourant, naming the time (s), the cell (annulus, sector,
// layer), its speed and the Courant number, in one line.
void checkAcousticCourant(const GasSolver& gas, const CylindricalGrid& grid, double time_s);

}  // namespace fbmr::fluid
