// The gas: an isothermal ideal gas of constant viscosity (docs/physics.md 5.1, 5.5), read from the
// scene keys fluid.temperature_k, fluid.molar_mass_kg_mol, fluid.viscosity_pa_s and
// fluid.initial_pressure_pa.
#pragma once

namespace fbmr {
class Scene;
}

namespace fbmr::fluid {

// Molar gas constant, J mol^-1 K^-1: CODATA 2018 (exact in the SI since 2019).
inline constexpr double c_molarGasConstant_J_mol_K = 8.314462618;

struct GasProperties {
  double temperature_K = 298.15;
  double molarMass_kg_mol = 0.02896;
  double viscosity_pa_s = 1.85e-5;
  double initialPressure_pa = 1e5;

  // R_s = R / M (J kg^-1 K^-1); 287.10 for M = 28.96 g/mol.
  double specificGasConstant_J_kg_K() const noexcept { return c_molarGasConstant_J_mol_K / molarMass_kg_mol; }
  // Ideal gas, docs/physics.md 5.1: rho = p M / (R T) (kg/m^3).
  double density_kg_m3(double pressure_pa) const noexcept {
    return pressure_pa / (specificGasConstant_J_kg_K() * temperature_K);
  }
  // Inverse: p = rho R_s T (Pa).
  double pressure_pa(double density_kg_m3) const noexcept {
    return density_kg_m3 * specificGasConstant_J_kg_K() * temperature_K;
  }
  // Density at the initial (and outlet) pressure: 1.168 kg/m^3 for air at 298.15 K, 1e5 Pa.
  double initialDensity_kg_m3() const noexcept { return density_kg_m3(initialPressure_pa); }
  // Isothermal sound speed c_T = sqrt(R_s T) = sqrt(dp/drho at constant T) (m/s), docs/physics.md 5.1:
  // 292.5 m/s for air at 298.15 K. It sets the acoustic time step and the outlet condition.
  double isothermalSoundSpeed_m_s() const noexcept;
  // nu = mu / rho at the initial pressure (m^2/s): 1.58e-5 for air.
  double initialKinematicViscosity_m2_s() const noexcept { return viscosity_pa_s / initialDensity_kg_m3(); }

  // The four fluid.* keys (each already range-checked positive by the scene schema).
  static GasProperties fromScene(const Scene& scene);
};

}  // namespace fbmr::fluid
