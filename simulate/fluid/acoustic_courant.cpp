#include "simulate/fluid/acoustic_courant.h"

#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/format.h"

namespace fbmr::fluid {

void checkAcousticCourant(const GasSolver& gas, const CylindricalGrid& grid, double time_s) {
  const GasDiagnostics& d = gas.diagnostics();
  if (!(d.maxAcousticCourant > c_maxAcousticCourant) && std::isfinite(d.maxAcousticCourant)) return;
  const CellIndex cell = grid.cellIndex(d.fastestCell);
  const GasConfig& c = gas.config();
  throw InstabilityError(
      "t = " + formatted("%.6g", time_s) + " s: gas cell (annulus " + std::to_string(cell.annulus) + ", sector " +
      std::to_string(cell.sector) + ", layer " + std::to_string(cell.layer) +
      ") at |u| = " + formatted("%.4g", d.maxSpeed_m_s) +
      " m/s gives an acoustic Courant number (|u| + c_T) dt / d_min = " + formatted("%.3g", d.maxAcousticCourant) +
      " > " + formatted("%.2g", c_maxAcousticCourant) +
      " (c_T = " + formatted("%.1f", c.gas.isothermalSoundSpeed_m_s()) + " m/s, gas step " +
      formatted("%.3g", c.timeStep_s) + " s, d_min = " + formatted("%.3g", gas.faces().shortestDistance_m() * 1e3) +
      " mm; docs/physics.md 6.3, hazard 16): the gas outran its step; use a smaller gas step "
      "(fluid.steps_per_particle_step, integration.time_step_s)");
}

}  // namespace fbmr::fluid
