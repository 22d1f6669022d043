#include "simulate/output/frame_diagnostics.h"

#include <limits>
#include <span>
#include <string_view>

#include "simulate/coupling/fluid_coupling.h"
#include "simulate/dem/packing.h"

namespace fbmr {

namespace {

using Source = FrameDiagnosticsSource;

enum class Defined {
  always,     // by the state or by sums that are NaN over no steps
  afterAStep  // by a step's contacts or the gas solver: NaN at a frame no step precedes
};

struct DiagnosticColumn {
  std::string_view name, unit;
  Defined defined;
  double (*value)(const Source&);
};

// The columns of every DEM run. The momentum balance of the particles' axial motion closes with
// these (and gas_force_z): (momentum_z(frame) - momentum_z(previous)) / interval
// = gas + cylinder + plate + lid - weight (docs/physics.md 3, 5.6).
constexpr DiagnosticColumn c_demColumns[] = {
    {"time", "s", Defined::always, [](const Source& s) { return s.state.time_s; }},
    {"kinetic_energy", "J", Defined::always, [](const Source& s) { return s.dem.kineticEnergy_j; }},
    {"max_overlap_fraction", "1", Defined::afterAStep, [](const Source& s) { return s.dem.maxOverlapFraction; }},
    {"contacts_per_particle", "1", Defined::afterAStep, [](const Source& s) { return s.dem.contactsPerParticle; }},
    {"max_speed", "m/s", Defined::always, [](const Source& s) { return s.dem.maxSpeed_m_s; }},
    {"steps_per_second", "1/s", Defined::always, [](const Source& s) { return s.stepsPerSecond; }},
    {"momentum_z", "kg m/s", Defined::always, [](const Source& s) { return s.dem.momentum_kg_m_s.z; }},
    {"weight", "N", Defined::always, [](const Source& s) { return s.dem.weight_N; }},
    {"cylinder_force_z", "N", Defined::always,
     [](const Source& s) { return s.forces.mean(s.forces.wall_N[dem::wallCylinder]); }},
    {"plate_force_z", "N", Defined::always,
     [](const Source& s) { return s.forces.mean(s.forces.wall_N[dem::wallPlate]); }},
    {"lid_force_z", "N", Defined::always, [](const Source& s) { return s.forces.mean(s.forces.wall_N[dem::wallLid]); }},
};

// The columns a coupled run adds (gas != null).
constexpr DiagnosticColumn c_gasColumns[] = {
    {"gas_force_z", "N", Defined::always, [](const Source& s) { return s.forces.mean(s.forces.external_N); }},
    {"pressure_drop", "Pa", Defined::afterAStep,
     [](const Source& s) { return s.gas->diagnostics().bedPressureDrop_pa; }},
    {"bed_height", "m", Defined::always,
     [](const Source& s) { return dem::measureBed(s.state, s.bedRadius_m).height_m; }},
    {"voidage_min", "1", Defined::afterAStep, [](const Source& s) { return s.gas->diagnostics().voidage.minVoidage; }},
    {"voidage_mean", "1", Defined::afterAStep,
     [](const Source& s) { return s.gas->diagnostics().voidage.meanVoidage; }},
    {"voidage_max", "1", Defined::afterAStep, [](const Source& s) { return s.gas->diagnostics().voidage.maxVoidage; }},
    {"cells_below_drag_voidage_min", "1", Defined::afterAStep,
     [](const Source& s) { return static_cast<double>(s.gas->diagnostics().voidage.cellsBelowMinimum); }},
    {"drag_voidage_clips", "1", Defined::afterAStep,
     [](const Source& s) { return static_cast<double>(s.gas->diagnostics().dragVoidageClips); }},
    {"inlet_mass_flow", "kg/s", Defined::afterAStep,
     [](const Source& s) { return s.gas->gas().diagnostics().inletMassFlow_kg_s; }},
    {"outlet_mass_flow", "kg/s", Defined::afterAStep,
     [](const Source& s) { return s.gas->gas().diagnostics().outletMassFlow_kg_s; }},
    {"gas_mass", "kg", Defined::afterAStep, [](const Source& s) { return s.gas->gas().diagnostics().gasMass_kg; }},
    {"gas_mass_balance_error", "1", Defined::afterAStep,
     [](const Source& s) { return s.gas->gas().diagnostics().massBalanceError; }},
    {"drag_force_z", "N", Defined::afterAStep, [](const Source& s) { return s.gas->diagnostics().dragForceZ_N; }},
    {"pressure_force_z", "N", Defined::afterAStep,
     [](const Source& s) { return s.gas->diagnostics().pressureForceZ_N; }},
    {"momentum_exchange_residual", "N", Defined::afterAStep,
     [](const Source& s) { return s.gas->diagnostics().momentumExchangeResidual_N; }},
    {"max_gas_speed", "m/s", Defined::afterAStep,
     [](const Source& s) { return s.gas->gas().diagnostics().maxSpeed_m_s; }},
};

void appendColumns(std::span<const DiagnosticColumn> columns, const Source& source, std::vector<DiagnosticValue>& row) {
  for (const DiagnosticColumn& c : columns) {
    const bool defined = c.defined == Defined::always || source.stepped;
    row.push_back({c.name, c.unit, defined ? c.value(source) : std::numeric_limits<double>::quiet_NaN()});
  }
}

}  // namespace

std::vector<DiagnosticValue> frameDiagnostics(const FrameDiagnosticsSource& source) {
  std::vector<DiagnosticValue> row;
  appendColumns(c_demColumns, source, row);
  if (source.gas) appendColumns(c_gasColumns, source, row);
  return row;
}

}  // namespace fbmr
