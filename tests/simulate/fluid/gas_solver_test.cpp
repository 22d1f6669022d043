// The gas solver alone (no particles): geometric conservation, uniform flow, the hydrostatic
// column, the acoustic pulse at the outlet, the inlet mass flow, gas mass conservation,
// checkerboard damping and checkpoint round trips (docs/physics.md 5.4, 8; hazards 13-16, 21, 23, 24).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "common/scene.h"
#include "simulate/fluid/gas_solver.h"
#include "tests/simulate/fluid/h5_test_support.h"

namespace fbmr::fluid {
namespace {

CylindricalGrid paperGrid() { return CylindricalGrid(5, 4.4e-3, 23, 5e-3); }

GasConfig quietConfig(const CylindricalGrid& grid, double gravity = 0.0) {
  GasConfig c;
  c.gravity_m_s2 = gravity;
  c.inletInterstitial_m_s.assign(grid.annuli(), 0.0);
  return c;
}

double maxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

TEST(GasSolver, UniformPressureAtRestHasZeroResidualInEveryCellEvenWithVaryingVoidage) {
  // Hazard 13: the four axis sectors, the wall cells and the non-conforming annulus interfaces.
  const CylindricalGrid grid = paperGrid();
  GasSolver gas(grid, quietConfig(grid));
  std::vector<double> eps(grid.cellCount());
  for (std::size_t c = 0; c < eps.size(); ++c) eps[c] = 0.35 + 0.6 * uniform01(3, RngStream::packing, c);
  gas.setVoidage(eps);
  const std::vector<double> p(grid.cellCount(), 1e5), zero(grid.cellCount(), 0.0);
  gas.setState(p, zero, zero, zero);
  const GasSolver::Residual r = gas.residual();
  // Scale: one face's pressure force per unit volume, p A / V ~ 1e5 / 3.5e-3 = 3e7 N/m^3.
  EXPECT_LT(maxAbs(r.mass), 1e-9);  // kg m^-3 s^-1: rounding of p -> alpha -> p
  EXPECT_LT(maxAbs(r.momX), 3e7 * 1e-13);
  EXPECT_LT(maxAbs(r.momY), 3e7 * 1e-13);
  EXPECT_LT(maxAbs(r.momZ), 3e7 * 1e-13);
  EXPECT_LT(maxAbs(std::vector<double>(gas.pressureGradientX().begin(), gas.pressureGradientX().end())), 1e-6);
}

TEST(GasSolver, EveryCellIsClosedAreaVectorsSumToZero) {
  const CylindricalGrid grid = paperGrid();
  const GasFaces faces(grid);
  std::vector<Vec3d> sum(grid.cellCount());
  for (const InteriorFace& f : faces.interior()) {
    sum[f.left].x += f.area_m2.x, sum[f.left].y += f.area_m2.y, sum[f.left].z += f.area_m2.z;
    sum[f.right].x -= f.area_m2.x, sum[f.right].y -= f.area_m2.y, sum[f.right].z -= f.area_m2.z;
  }
  for (const auto* list : {&faces.wall(), &faces.bottom(), &faces.top()})
    for (const BoundaryFace& f : *list)
      sum[f.cell].x += f.area_m2.x, sum[f.cell].y += f.area_m2.y, sum[f.cell].z += f.area_m2.z;
  for (std::size_t c = 0; c < sum.size(); ++c) {
    // Faces of ~2e-5 m^2: rounding of 5e-14 relative.
    EXPECT_NEAR(sum[c].x, 0.0, 1e-18) << "cell " << c;
    EXPECT_NEAR(sum[c].y, 0.0, 1e-18) << "cell " << c;
    EXPECT_NEAR(sum[c].z, 0.0, 1e-18) << "cell " << c;
  }
  EXPECT_EQ(faces.wall().size(), 36u * 23u);
  EXPECT_EQ(faces.bottom().size(), 100u);
  EXPECT_NEAR(faces.shortestDistance_m(), 3.46e-3, 0.01e-3);  // neighbouring sectors, pi dr / 4
}

TEST(GasSolver, UniformAxialFlowStaysUniform) {
  const CylindricalGrid grid = paperGrid();
  GasConfig config = quietConfig(grid);
  config.inletVoidage = 1.0;
  config.inletInterstitial_m_s.assign(grid.annuli(), 0.5);
  GasSolver gas(grid, config);
  const std::vector<double> p(grid.cellCount(), 1e5), zero(grid.cellCount(), 0.0), w(grid.cellCount(), 0.5);
  gas.setState(p, zero, zero, w);
  for (int s = 0; s < 4000; ++s) gas.step();  // 5 ms: the gas crosses 2.5 mm, sound 12 domain heights
  double worstW = 0.0, worstLateral = 0.0, worstP = 0.0;
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    const Vec3d u = gas.velocity(c);
    worstW = std::max(worstW, std::abs(u.z - 0.5));
    worstLateral = std::max({worstLateral, std::abs(u.x), std::abs(u.y)});
    worstP = std::max(worstP, std::abs(gas.pressure(c) - 1e5));
  }
  EXPECT_LT(worstW, 1e-9);
  EXPECT_LT(worstLateral, 1e-9);
  EXPECT_LT(worstP, 1e-6);
}

TEST(GasSolver, HydrostaticColumnHasNoSpuriousCurrents) {
  // Hazard 14: p(z) = p_inf exp(g (H - z) / c^2) ~ p_0 - rho g (z - H), no currents.
  const CylindricalGrid grid = paperGrid();
  GasSolver gas(grid, quietConfig(grid, 9.81));
  const double c2 = std::pow(gas.config().gas.isothermalSoundSpeed_m_s(), 2);
  for (int s = 0; s < 8000; ++s) gas.step();  // 10 ms
  double worstU = 0.0, worstP = 0.0;
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    const Vec3d u = gas.velocity(c);
    worstU = std::max(worstU, std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z));
    const double expected = 1e5 * std::exp(9.81 * (0.115 - gas.faces().centroids()[c].z) / c2);
    worstP = std::max(worstP, std::abs(gas.pressure(c) - expected));
  }
  EXPECT_LT(worstU, 1e-6);
  EXPECT_LT(worstP, 1e-4);
  // The column's weight: bottom minus top pressure = rho g H = 1.317 Pa.
  EXPECT_NEAR(gas.diagnostics().bottomPressure_pa - gas.diagnostics().topPressure_pa, 1.168 * 9.81 * 0.115, 0.002);
}

// Launches a plane Gaussian pulse travelling up (w' = p' / (rho c)) and returns the largest
// pressure perturbation left in the domain after it should have left, relative to its amplitude.
double reflectedFraction(OutletKind outlet) {
  const CylindricalGrid grid(5, 4.4e-3, 92, 1.25e-3);  // 115 mm in 1.25 mm layers
  GasConfig config = quietConfig(grid);
  config.outlet = outlet;
  GasSolver gas(grid, config);
  const double c = config.gas.isothermalSoundSpeed_m_s(), rho = config.gas.initialDensity_kg_m3();
  const double amplitude = 10.0, centre = 0.04, width = 0.008;
  std::vector<double> p(grid.cellCount()), w(grid.cellCount()), zero(grid.cellCount(), 0.0);
  for (std::size_t k = 0; k < grid.cellCount(); ++k) {
    const double z = gas.faces().centroids()[k].z;
    const double dp = amplitude * std::exp(-0.5 * std::pow((z - centre) / width, 2));
    p[k] = 1e5 + dp;
    w[k] = dp / (rho * c);
  }
  gas.setState(p, zero, zero, w);
  // The pulse's tail (centre - 4 width) leaves after (0.115 - 0.008) / c = 0.37 ms; the
  // reflection then needs another 0.39 ms to reach the inlet.
  const int leave = static_cast<int>(0.37e-3 / config.timeStep_s);
  for (int s = 0; s < leave; ++s) gas.step();
  double worst = 0.0;
  for (int s = 0; s < 200; ++s) {
    gas.step();
    for (std::size_t k = 0; k < grid.cellCount(); ++k) worst = std::max(worst, std::abs(gas.pressure(k) - 1e5));
  }
  return worst / amplitude;
}

TEST(GasSolver, AcousticPulseLeavesThroughTheCharacteristicOutlet) {
  // Hazard 15: a few percent at most with the NSCBC of docs/physics.md 8.1; nearly total with a fixed
  // outlet pressure.
  const double nscbc = reflectedFraction(OutletKind::characteristic);
  const double fixed = reflectedFraction(OutletKind::fixedPressure);
  std::printf("reflected fraction: characteristic %.4f, fixed pressure %.4f\n", nscbc, fixed);
  EXPECT_LT(nscbc, 0.05);
  EXPECT_GT(fixed, 0.5);
}

TEST(GasSolver, InletMassFlowMatchesTable3AndGasMassIsConserved) {
  // Hazard 21: m_dot = rho_g Q = 1.060e-3 kg/s for Table 3's velocities (Q = 9.07e-4 m^3/s).
  const CylindricalGrid grid = paperGrid();
  const Scene scene = Scene::fromString("[fluid]\nsuperficial_velocity_m_s = 0.59664\n[gravity]\n", "inlet.toml");
  GasConfig config = GasConfig::fromScene(scene, grid, 1.25e-6);
  EXPECT_NEAR(config.inletInterstitial_m_s[0], 1.83, 1e-4);
  EXPECT_NEAR(config.inletInterstitial_m_s[4], 0.89, 1e-4);
  GasSolver gas(grid, config);
  const double rho = gas.density(0);
  gas.step();
  EXPECT_NEAR(gas.diagnostics().inletMassFlow_kg_s, rho * 0.59664 * 3.14159265358979 * 0.022 * 0.022, 1e-9);
  EXPECT_NEAR(gas.diagnostics().inletMassFlow_kg_s, 1.060e-3, 0.002e-3);
  for (int s = 0; s < 16000; ++s) gas.step();  // 20 ms: the start-up wave has left, the flow is through
  const GasDiagnostics& d = gas.diagnostics();
  EXPECT_NEAR(d.inletMassFlow_kg_s, 1.060e-3, 0.003e-3);
  EXPECT_NEAR(d.outletMassFlow_kg_s / d.inletMassFlow_kg_s, 1.0, 0.02);
  EXPECT_LT(std::abs(d.massBalanceError), 1e-12);
  EXPECT_LT(d.maxSpeed_m_s, 5.0);
}

TEST(GasSolver, PressureDissipationDampsTheCheckerboardMode) {
  const CylindricalGrid grid = paperGrid();
  auto checkerboardLeft = [&](double xi) {
    GasConfig config = quietConfig(grid);
    config.pressureDissipation = xi;
    GasSolver gas(grid, config);
    std::vector<double> p(grid.cellCount()), zero(grid.cellCount(), 0.0);
    for (std::size_t c = 0; c < p.size(); ++c) p[c] = 1e5 + ((grid.cellIndex(c).layer % 2) ? 1.0 : -1.0);
    gas.setState(p, zero, zero, zero);
    // The mode decays as exp(-4 xi c_T t / dz): 0.31 after 0.05 ms with xi = 0.1. Its envelope
    // travels at c_T, so in 0.05 ms the boundaries' influence (15 mm) has not reached layers 8-14.
    for (int s = 0; s < 40; ++s) gas.step();
    double amplitude = 0.0;
    for (std::size_t c = 0; c < p.size(); ++c) {
      const auto ci = grid.cellIndex(c);
      if (ci.layer < 8 || ci.layer > 14) continue;
      amplitude = std::max(amplitude, std::abs(gas.pressure(c) - gas.pressure(c + grid.cellsPerLayer())) / 2);
    }
    return amplitude;
  };
  const double damped = checkerboardLeft(0.1), undamped = checkerboardLeft(0.0);
  std::printf("checkerboard left after 0.05 ms: xi = 0.1: %.3g Pa, xi = 0: %.3g Pa (of 1 Pa)\n", damped, undamped);
  EXPECT_NEAR(damped, std::exp(-4.0 * 0.1 * 292.5 * 0.05e-3 / 5e-3), 0.03);
  EXPECT_GT(undamped, 0.95);
}

TEST(GasSolver, SavedStateRestoresBitForBit) {
  // The gas (cells, AB3 history, mass balance, outlet) saved as named datasets and restored into a
  // fresh solver continues with the same bits as the one that was not interrupted.
  const CylindricalGrid grid = paperGrid();
  const Scene scene = Scene::fromString("[fluid]\n[gravity]\n", "restart.toml");
  GasSolver a(grid, GasConfig::fromScene(scene, grid, 1.25e-6));
  for (int s = 0; s < 50; ++s) a.step();
  const std::string saved = h5test::scratchH5("gas_saved"), after = h5test::scratchH5("gas_after"),
                    again = h5test::scratchH5("gas_again");
  h5test::saveGroup(saved, [&](hid_t g) { a.save(g); });
  GasSolver b(grid, GasConfig::fromScene(scene, grid, 1.25e-6));
  h5test::restoreGroup(saved, [&](hid_t g, const std::string& file) { b.restore(g, file); });
  for (int s = 0; s < 50; ++s) {
    a.step();
    b.step();
  }
  h5test::saveGroup(after, [&](hid_t g) { a.save(g); });
  h5test::saveGroup(again, [&](hid_t g) { b.save(g); });
  const h5test::NumericContents contents = h5test::numericContents(after);
  EXPECT_TRUE(h5test::sameBits(contents, h5test::numericContents(again)));
  EXPECT_EQ(contents.count("eps_rho") + contents.count("momentum") + contents.count("outlet/density"), 3u);
  EXPECT_EQ(contents.at("@steps"), std::vector<double>{100.0});
  // A gas of another grid is refused, naming the dataset.
  const CylindricalGrid small(2, 4.4e-3, 3, 5e-3);
  GasSolver other(small, GasConfig::fromScene(scene, small, 1.25e-6));
  try {
    h5test::restoreGroup(saved, [&](hid_t g, const std::string& file) { other.restore(g, file); });
    FAIL() << "a gas of another grid was restored";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("eps_rho"), std::string::npos) << e.what();
  }
  for (const auto& path : {saved, after, again}) std::filesystem::remove(path);
}

// A gas that has blown up (here: one cell's gas fraction made NaN) is an instability (exit 5),
// named as the gas solver's, not an internal error.
TEST(GasSolver, ANonFiniteStateIsAnInstability) {
  const CylindricalGrid grid = paperGrid();
  const Scene scene = Scene::fromString("[fluid]\n[gravity]\n", "blowup.toml");
  GasSolver gas(grid, GasConfig::fromScene(scene, grid, 1.25e-6));
  GasState state = gas.state();
  state.alpha[grid.cellCount() / 2] = NAN;  // the gas of one cell
  gas.setGasState(state);
  try {
    gas.step();
    FAIL() << "a NaN gas state stepped without an error";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("the gas state is not finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fbmr::fluid
