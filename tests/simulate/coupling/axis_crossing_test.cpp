// A particle crossing the grid's axis while the gas flows (docs/physics.md 5.6, 7.3; hazard 22),
// coupled both ways inside a DemSystem: one particle at 0.5 m/s along x, through the four axis
// sectors (and once straight through the axis point), in a gas rising uniformly at U = 0.6 m/s.
// Along the whole path the drag must be the closed form of a sphere in uniform flow, Wen & Yu's
// F_d = 3 pi mu d eps^{-2.65} (1 + 0.15 Re^0.687) (u - v), Re = eps rho |u - v| d / mu, u = U / eps
// (docs/physics.md 4.2), with eps between the particle's own cell voidage 1 - V_p / V_cell and 1
// (a 1 % band in F_d), and it must change smoothly from step to step: no jump where the particle
// enters, straddles or leaves an axis sector, no NaN at r = 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/scene.h"
#include "simulate/coupling/fluid_coupling.h"
#include "tests/simulate/dem/dem_test_support.h"

namespace fbmr::coupling {
namespace {

constexpr double c_radius_m = 0.6e-3, c_u_m_s = 0.6, c_mu_pa_s = 1.85e-5, c_rho_kg_m3 = 1.168, c_dt_s = 1.25e-6;

// Two annuli of 4.4 mm, four layers of 20 mm (axis cells of 3.0e-7 m^3: V_p / V_cell = 0.003).
const char* c_scene =
    "[particles]\ncount = 1\n[bed]\ndiameter_m = 0.0176\nheight_m = 0.08\n"
    "[fluid]\ndrag = \"wen_yu\"\ninlet_profile = \"uniform\"\ninlet_voidage = 1.0\nsuperficial_velocity_m_s = 0.6\n"
    "annuli = 2\nlayers = 4\nlayer_height_m = 0.02\n";

// Wen & Yu's drag (N) on a sphere of velocity (vx, vz) at voidage eps in gas rising at U / eps.
struct Drag {
  double x, z;
};
Drag closedFormDrag(double vx, double vz, double eps) {
  const double d = 2 * c_radius_m, ux = -vx, uz = c_u_m_s / eps - vz;
  const double slip = std::hypot(ux, uz), re = eps * c_rho_kg_m3 * slip * d / c_mu_pa_s;
  const double k = 3 * M_PI * c_mu_pa_s * d * std::pow(eps, -2.65) * (1 + 0.15 * std::pow(re, 0.687));
  return {k * ux, k * uz};
}

struct Crossing {
  double worstLow = 1.0, worstHigh = 0.0;  // measured / closed-form drag at eps = 1 and at the cell's own eps
  double worstJump = 0.0;                  // largest step-to-step change of the drag, relative
  double xEnd = 0.0, yEnd = 0.0, vxEnd = 0.0;
  bool finite = true;
};

Crossing cross(double y0) {
  const Scene scene = Scene::fromString(c_scene, "axis.toml");
  FluidCoupling coupling(scene, c_dt_s);
  dem::DemConfig c = dem::testing::paperConfig(c_dt_s);
  c.bedRadius_m = 0.0088;
  c.domainHeight_m = 0.08;
  // The gas settles into its uniform rise for 4 ms while the particle approaches from x = -6 mm.
  dem::DemSystem sys(c, dem::testing::makeState({{-6e-3, y0, 0.01, 0.5, 0, 0}}));
  sys.addExternalForce(&coupling);
  const double cellVolume = M_PI * 4.4e-3 * 4.4e-3 / 4 * 0.02,
               particleVolume = 4.0 / 3.0 * M_PI * std::pow(c_radius_m, 3);
  const double epsOwn = 1 - particleVolume / cellVolume;
  Crossing out;
  double previous = 0.0;
  for (int k = 0; k < 19200; ++k) {  // 24 ms: x from -6 mm to +6 mm
    sys.step();
    const auto& s = sys.state();
    const double fx = coupling.dragForce().x[0], fz = coupling.dragForce().z[0];
    out.finite = out.finite && std::isfinite(fx) && std::isfinite(fz) && std::isfinite(s.position.x[0]);
    const double magnitude = std::hypot(fx, fz);
    const bool compare = k > 3200;  // after the gas's start-up (an acoustic transient)
    if (compare) out.worstJump = std::max(out.worstJump, std::abs(magnitude - previous) / magnitude);
    previous = magnitude;
    if (!compare) continue;
    const Drag at1 = closedFormDrag(s.velocity.x[0], s.velocity.z[0], 1.0);
    const Drag atOwn = closedFormDrag(s.velocity.x[0], s.velocity.z[0], epsOwn);
    out.worstLow = std::min({out.worstLow, fx / at1.x, fz / at1.z});
    out.worstHigh = std::max({out.worstHigh, fx / atOwn.x, fz / atOwn.z});
  }
  out.xEnd = sys.state().position.x[0];
  out.yEnd = sys.state().position.y[0];
  out.vxEnd = sys.state().velocity.x[0];
  return out;
}

TEST(AxisCrossing, DragStaysTheUniformFlowClosedFormAndSmoothThroughTheAxisCells) {
  for (double y0 : {0.25e-3, 0.0}) {
    const Crossing o = cross(y0);
    std::printf(
        "y0 = %g mm: drag / closed form in [%.4f (eps = 1), %.4f (own cell)], largest step change %.2e, "
        "end x = %.3f mm, y = %.3g mm, vx = %.5f m/s\n",
        y0 * 1e3, o.worstLow, o.worstHigh, o.worstJump, o.xEnd * 1e3, o.yEnd * 1e3, o.vxEnd);
    EXPECT_TRUE(o.finite) << "y0 = " << y0;
    EXPECT_GT(o.xEnd, 5.5e-3) << "the particle crossed the axis";
    // Between the closed forms at eps = 1 and at its own cell's eps (the band of the split), with
    // 1 % for the gas's response to the particle (two-way coupling) and the discrete gas.
    EXPECT_GT(o.worstLow, 0.99) << "y0 = " << y0;
    EXPECT_LT(o.worstHigh, 1.01) << "y0 = " << y0;
    EXPECT_LT(o.worstJump, 2e-3) << "y0 = " << y0 << ": the drag jumps somewhere on the path";
    EXPECT_NEAR(o.yEnd, y0, 1e-6) << "no lateral push across the path (1e-4 of it)";
  }
}

}  // namespace
}  // namespace fbmr::coupling
