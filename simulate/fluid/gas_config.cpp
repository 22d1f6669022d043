// GasConfig from the scene's [fluid] and [gravity] tables (docs/physics.md 8, 10).
#include <cmath>
#include <string>

#include "common/choice.h"
#include "common/errors.h"
#include "common/scene.h"
#include "simulate/fluid/gas_solver.h"

namespace fbmr::fluid {
namespace {

enum class InletProfile { table3, uniform };
// The gas at the tube wall: full slip is the one condition the solver implements (docs/physics.md
// 8.3); the key is read so that a scene naming it is checked and never reported as unused.
enum class GasWall { fullSlip };

constexpr ChoiceTable<OutletKind, 2> c_outletNames{
    {{"characteristic", OutletKind::characteristic}, {"fixed_pressure", OutletKind::fixedPressure}}};
constexpr ChoiceTable<InletProfile, 2> c_inletProfileNames{
    {{"table3", InletProfile::table3}, {"uniform", InletProfile::uniform}}};
constexpr ChoiceTable<GasWall, 1> c_gasWallNames{{{"full_slip", GasWall::fullSlip}}};

}  // namespace

GasConfig GasConfig::fromScene(const Scene& scene, const CylindricalGrid& grid, double gasTimeStep_s) {
  GasConfig c;
  c.gas = GasProperties::fromScene(scene);
  c.gravity_m_s2 = scene.hasTable("gravity") ? scene.getDouble("gravity.acceleration_m_s2") : 0.0;
  c.timeStep_s = gasTimeStep_s;
  c.inletVoidage = scene.getDouble("fluid.inlet_voidage");
  c.outletPressure_pa = c.gas.initialPressure_pa;
  c.outletRelaxation = scene.getDouble("fluid.outlet_relaxation");
  c.pressureDissipation = scene.getDouble("fluid.pressure_dissipation");
  c.momentumDissipation = scene.getDouble("fluid.momentum_dissipation");
  c.outlet = scene.getChoice("fluid.outlet", c_outletNames);
  scene.getChoice("fluid.wall", c_gasWallNames);

  const double superficial = scene.getDouble("fluid.superficial_velocity_m_s");
  const int annuli = grid.annuli();
  c.inletInterstitial_m_s.assign(annuli, superficial / c.inletVoidage);
  if (scene.getChoice("fluid.inlet_profile", c_inletProfileNames) == InletProfile::table3) {
    // Table 3: the inner annuli (all but the outermost) at one interstitial velocity, the outer one
    // at another; scaled so that the mean superficial velocity over the tube is the scene's.
    const double inner = scene.getDouble("fluid.inlet_velocity_inner_m_s");
    const double outer = scene.getDouble("fluid.inlet_velocity_outer_m_s");
    double flux = 0.0, area = 0.0;  // in units of the annulus-0 area; annulus i has area (2i + 1)
    for (int i = 0; i < annuli; ++i) {
      const double u = (i + 1 < annuli || annuli == 1) ? inner : outer;
      c.inletInterstitial_m_s[i] = u;
      flux += c.inletVoidage * u * (2 * i + 1);
      area += 2 * i + 1;
    }
    const double profileMean = flux / area;
    if (profileMean > 0.0)
      for (double& u : c.inletInterstitial_m_s) u *= superficial / profileMean;
    else if (superficial > 0.0)
      throw InputError(scene.where("fluid.inlet_velocity_inner_m_s") +
                       ": the Table 3 inlet profile is zero everywhere but fluid.superficial_velocity_m_s is " +
                       std::to_string(superficial) + " m/s");
  }
  return c;
}

}  // namespace fbmr::fluid
