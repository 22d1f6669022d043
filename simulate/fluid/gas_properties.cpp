#include "simulate/fluid/gas_properties.h"

#include <cmath>

#include "common/scene.h"

namespace fbmr::fluid {

double GasProperties::isothermalSoundSpeed_m_s() const noexcept {
  return std::sqrt(specificGasConstant_J_kg_K() * temperature_K);
}

GasProperties GasProperties::fromScene(const Scene& scene) {
  GasProperties g;
  g.temperature_K = scene.getDouble("fluid.temperature_k");
  g.molarMass_kg_mol = scene.getDouble("fluid.molar_mass_kg_mol");
  g.viscosity_pa_s = scene.getDouble("fluid.viscosity_pa_s");
  g.initialPressure_pa = scene.getDouble("fluid.initial_pressure_pa");
  return g;
}

}  // namespace fbmr::fluid
