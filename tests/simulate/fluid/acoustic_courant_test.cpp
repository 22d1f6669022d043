// The runtime acoustic Courant guard (docs/physics.md 6.3, hazard 16): after a gas step whose
// (|u| + c_T) dt / d_min exceeds 0.3 the run stops with one line naming the time, the cell and the
// number; below it nothing happens. The number is computed here from c_T = sqrt(R T / M) and the
// paper grid's shortest centroid distance, d_min = 3.46 mm (docs/physics.md 6.3).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/errors.h"
#include "simulate/fluid/acoustic_courant.h"

namespace fbmr::fluid {
namespace {

// Gas at 1e5 Pa with a uniform axial velocity w (m/s) in every cell, and in one cell (annulus 2,
// sector 5, layer 7) a faster one; one step of dt.
void stepWithFastCell(const CylindricalGrid& grid, double dt, double w, double wFast) {
  GasConfig config;
  config.gravity_m_s2 = 0.0;
  config.timeStep_s = dt;
  config.inletVoidage = 1.0;
  config.inletInterstitial_m_s.assign(grid.annuli(), w);
  GasSolver gas(grid, config);
  std::vector<double> p(grid.cellCount(), 1e5), zero(grid.cellCount(), 0.0), uz(grid.cellCount(), w);
  std::size_t fast = 0;
  for (std::size_t c = 0; c < grid.cellCount(); ++c)
    if (grid.cellIndex(c) == CellIndex{2, 5, 7}) fast = c;
  uz[fast] = wFast;
  gas.setState(p, zero, zero, uz);
  gas.step();
  checkAcousticCourant(gas, grid, 0.125);
}

TEST(AcousticCourant, GasThatOutrunsItsStepStopsWithTheTimeTheCellAndTheNumber) {
  const CylindricalGrid grid(5, 4.4e-3, 23, 5e-3);
  const double cT = std::sqrt(8.314462618 * 298.15 / 0.02896), dMin = 3.46e-3;
  const double dt = 0.25 * dMin / cT;  // 0.25 at rest: the start-up check's margin
  // 0.29 and 0.31 with the fast cell's speed: (w + c_T) dt / d_min.
  const double below = 0.29 * dMin / dt - cT, above = 0.31 * dMin / dt - cT;
  EXPECT_NO_THROW(stepWithFastCell(grid, dt, 1.0, below)) << "|u| = " << below << " m/s";
  try {
    stepWithFastCell(grid, dt, 1.0, above);
    FAIL() << "no InstabilityError at |u| = " << above << " m/s";
  } catch (const InstabilityError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind("t = 0.125 s: gas cell (annulus 2, sector 5, layer 7)", 0), 0u) << msg;
    EXPECT_NE(msg.find("acoustic Courant number (|u| + c_T) dt / d_min = 0.31 > 0.3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("hazard 16"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace fbmr::fluid
