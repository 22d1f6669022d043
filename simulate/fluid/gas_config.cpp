// GasConfig from the scene's [fluid] and [gravity] tables (docs/physics.md 8, 10).
#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/scene.h"
#include "simulate/fluid/gas_solver.h"

namespace fbmr::fluid {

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
  c.outlet = scene.getString("fluid.outlet") == "fixed_pressure" ? OutletKind::fixedPressure : OutletKind::characteristic;

  const double superficial = scene.getDouble("fluid.superficial_velocity_m_s");
  const int annuli = grid.annuli();
  c.inletInterstitial_m_s.assign(annuli, superficial / c.inletVoidage);
  if (scene.getString("fluid.inlet_profile") == "table3") {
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
