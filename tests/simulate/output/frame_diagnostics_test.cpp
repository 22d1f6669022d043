// Unit tests of simulate/output/frame_diagnostics.cpp: the /diagnostics columns of docs/formats.md
// ("Recordings") in their order with their units, each value read from its source, the force
// means over the frame's steps, and NaN where no step of the run precedes the frame.
#include "simulate/output/frame_diagnostics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/scene.h"
#include "simulate/coupling/fluid_coupling.h"

namespace fbmr {
namespace {

std::vector<std::string> names(const std::vector<DiagnosticValue>& row) {
  std::vector<std::string> out;
  for (const auto& c : row) out.emplace_back(c.name);
  return out;
}

std::vector<std::string> units(const std::vector<DiagnosticValue>& row) {
  std::vector<std::string> out;
  for (const auto& c : row) out.emplace_back(c.unit);
  return out;
}

double valueOf(const std::vector<DiagnosticValue>& row, const std::string& name) {
  for (const auto& c : row)
    if (c.name == name) return c.value;
  ADD_FAILURE() << "no column " << name;
  return 0.0;
}

const std::vector<std::string> c_demNames{
    "time",       "kinetic_energy", "max_overlap_fraction", "contacts_per_particle", "max_speed",  "steps_per_second",
    "momentum_z", "weight",         "cylinder_force_z",     "plate_force_z",         "lid_force_z"};

struct DemFrame {
  dem::ParticleState state;
  dem::DemDiagnostics dem;
  AxialForceSums forces;
  DemFrame() {
    state.time_s = 0.25;
    dem.kineticEnergy_j = 1.5e-6;
    dem.maxOverlapFraction = 2e-3;
    dem.contactsPerParticle = 4.5;
    dem.maxSpeed_m_s = 0.3;
    dem.momentum_kg_m_s = {1.0, 2.0, -3e-5};
    dem.weight_N = 0.02;
  }
  FrameDiagnosticsSource source(bool stepped, const coupling::FluidCoupling* gas = nullptr) const {
    return {state, dem, forces, gas, 5e-3, 1234.0, stepped};
  }
};

TEST(FrameDiagnostics, DemRunHasTheDocumentedColumnsAndUnits) {
  const DemFrame f;
  const auto row = frameDiagnostics(f.source(true));
  EXPECT_EQ(names(row), c_demNames);
  EXPECT_EQ(units(row), (std::vector<std::string>{"s", "J", "1", "1", "m/s", "1/s", "kg m/s", "N", "N", "N", "N"}));
}

TEST(FrameDiagnostics, ValuesComeFromTheStateTheDemAndTheFrameForceMeans) {
  DemFrame f;
  // Three steps: each wall's mean is its sum / 3.
  f.forces.add({{{0, 0, 0.3}, {0, 0, 0.06}, {0, 0, -0.003}}, {0, 0, 0.9}});
  f.forces.add({{{0, 0, 0.3}, {0, 0, 0.06}, {0, 0, -0.003}}, {0, 0, 0.9}});
  f.forces.add({{{0, 0, 0.3}, {0, 0, 0.06}, {0, 0, -0.003}}, {0, 0, 0.9}});
  const auto row = frameDiagnostics(f.source(true));
  EXPECT_EQ(valueOf(row, "time"), 0.25);
  EXPECT_EQ(valueOf(row, "kinetic_energy"), 1.5e-6);
  EXPECT_EQ(valueOf(row, "max_overlap_fraction"), 2e-3);
  EXPECT_EQ(valueOf(row, "contacts_per_particle"), 4.5);
  EXPECT_EQ(valueOf(row, "max_speed"), 0.3);
  EXPECT_EQ(valueOf(row, "steps_per_second"), 1234.0);
  EXPECT_EQ(valueOf(row, "momentum_z"), -3e-5);
  EXPECT_EQ(valueOf(row, "weight"), 0.02);
  EXPECT_DOUBLE_EQ(valueOf(row, "cylinder_force_z"), 0.3);
  EXPECT_DOUBLE_EQ(valueOf(row, "plate_force_z"), 0.06);
  EXPECT_DOUBLE_EQ(valueOf(row, "lid_force_z"), -0.003);
}

TEST(FrameDiagnostics, BeforeAnyStepWhatAStepComputesIsNaN) {
  const DemFrame f;  // no steps summed
  const auto row = frameDiagnostics(f.source(false));
  for (const char* name :
       {"max_overlap_fraction", "contacts_per_particle", "cylinder_force_z", "plate_force_z", "lid_force_z"})
    EXPECT_TRUE(std::isnan(valueOf(row, name))) << name;
  // What the state gives stays.
  EXPECT_EQ(valueOf(row, "kinetic_energy"), 1.5e-6);
  EXPECT_EQ(valueOf(row, "momentum_z"), -3e-5);
}

TEST(FrameDiagnostics, CoupledRunAddsTheGasColumnsAfterTheDems) {
  const Scene scene = Scene::fromString(
      "[particles]\ncount = 1\n[fluid]\ninlet_profile = \"uniform\"\nannuli = 2\n[bed]\ndiameter_m = 0.0176\n",
      "gas.toml");
  const coupling::FluidCoupling gas(scene, 1.25e-6);
  DemFrame f;
  f.forces.add({{}, {0, 0, 0.5}});
  f.forces.add({{}, {0, 0, 0.7}});
  const auto row = frameDiagnostics(f.source(false, &gas));
  std::vector<std::string> expected = c_demNames;
  expected.insert(expected.end(), {"gas_force_z", "pressure_drop", "bed_height", "voidage_min", "voidage_mean",
                                   "voidage_max", "cells_below_drag_voidage_min", "drag_voidage_clips",
                                   "inlet_mass_flow", "outlet_mass_flow", "gas_mass", "gas_mass_balance_error",
                                   "drag_force_z", "pressure_force_z", "momentum_exchange_residual", "max_gas_speed"});
  EXPECT_EQ(names(row), expected);
  const std::vector<std::string> allUnits = units(row);
  const std::vector<std::string> gasUnits(allUnits.begin() + 11, allUnits.end());
  EXPECT_EQ(gasUnits, (std::vector<std::string>{"N", "Pa", "m", "1", "1", "1", "1", "1", "kg/s", "kg/s", "kg", "1", "N",
                                                "N", "N", "m/s"}));
  EXPECT_DOUBLE_EQ(valueOf(row, "gas_force_z"), 0.6);  // (0.5 + 0.7) / 2, summed steps of the frame
  EXPECT_EQ(valueOf(row, "bed_height"), 0.0);          // no particles: the bed's top is the plate
  for (std::size_t k = 11; k < row.size(); ++k) {
    if (row[k].name == "gas_force_z" || row[k].name == "bed_height") continue;
    EXPECT_TRUE(std::isnan(row[k].value)) << row[k].name << " before the first step";
  }
  // After a step, the gas columns are the coupling's and the solver's own diagnostics.
  const auto stepped = frameDiagnostics(f.source(true, &gas));
  EXPECT_EQ(valueOf(stepped, "pressure_drop"), gas.diagnostics().bedPressureDrop_pa);
  EXPECT_EQ(valueOf(stepped, "gas_mass"), gas.gas().diagnostics().gasMass_kg);
  EXPECT_EQ(valueOf(stepped, "voidage_max"), gas.diagnostics().voidage.maxVoidage);
}

}  // namespace
}  // namespace fbmr
