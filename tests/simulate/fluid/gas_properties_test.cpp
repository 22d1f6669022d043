// Gas properties (docs/physics.md 5.1, 5.5): ideal-gas density, isothermal sound speed, scene keys.
#include <gtest/gtest.h>

#include <cmath>

#include "common/scene.h"
#include "simulate/fluid/gas_properties.h"

namespace fbmr::fluid {
namespace {

TEST(GasProperties, AirAtThePapersConditions) {
  const GasProperties air = GasProperties::fromScene(Scene::fromString("[fluid]\n", "air.toml"));
  EXPECT_DOUBLE_EQ(air.temperature_K, 298.15);
  EXPECT_DOUBLE_EQ(air.molarMass_kg_mol, 0.02896);
  EXPECT_DOUBLE_EQ(air.viscosity_pa_s, 1.85e-5);
  EXPECT_DOUBLE_EQ(air.initialPressure_pa, 1e5);
  // docs/physics.md 5.5: rho_g = 1.168 kg/m^3, nu = 1.58e-5 m^2/s, c_T = 292.5 m/s.
  EXPECT_NEAR(air.initialDensity_kg_m3(), 1.168, 0.0005);
  EXPECT_NEAR(air.initialKinematicViscosity_m2_s(), 1.58e-5, 0.005e-5);
  EXPECT_NEAR(air.isothermalSoundSpeed_m_s(), 292.5, 0.1);
  // R_s = R / M = 287.10 J/(kg K) (docs/physics.md 5.1 quotes 287.05, the value for M = 28.965 g/mol).
  EXPECT_NEAR(air.specificGasConstant_J_kg_K(), 287.10, 0.01);
}

TEST(GasProperties, IdealGasIsLinearInPressureAndSoundSpeedIsDpDrho) {
  const GasProperties air;
  EXPECT_NEAR(air.density_kg_m3(2e5), 2.0 * air.density_kg_m3(1e5), 1e-14);
  EXPECT_NEAR(air.pressure_pa(air.density_kg_m3(123456.0)), 123456.0, 1e-9);
  // c_T^2 = dp/drho at constant temperature; the bed's 159 Pa changes rho by 0.16 %.
  const double c2 = (air.pressure_pa(1.2) - air.pressure_pa(1.1)) / 0.1;
  EXPECT_NEAR(std::sqrt(c2), air.isothermalSoundSpeed_m_s(), 1e-9);
  EXPECT_NEAR(air.density_kg_m3(1e5 + 158.7) / air.density_kg_m3(1e5) - 1.0, 0.0016, 0.00005);
}

TEST(GasProperties, SceneKeysAreRead) {
  const Scene s = Scene::fromString("[fluid]\n", "gas.toml",
                                    {"fluid.temperature_k=350", "fluid.molar_mass_kg_mol=0.004",
                                     "fluid.viscosity_pa_s=2e-5", "fluid.initial_pressure_pa=2e5"});
  const GasProperties he = GasProperties::fromScene(s);
  EXPECT_DOUBLE_EQ(he.temperature_K, 350.0);
  EXPECT_DOUBLE_EQ(he.viscosity_pa_s, 2e-5);
  EXPECT_NEAR(he.initialDensity_kg_m3(), 2e5 * 0.004 / (c_molarGasConstant_J_mol_K * 350.0), 1e-15);
  EXPECT_NEAR(he.isothermalSoundSpeed_m_s(), std::sqrt(c_molarGasConstant_J_mol_K / 0.004 * 350.0), 1e-9);
}

}  // namespace
}  // namespace fbmr::fluid
