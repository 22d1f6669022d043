// DemRunLoop's part of a checkpoint (docs/formats.md, "State files and checkpoints"): the axial
// force sums of the frame under way and the summary's running sums, as attributes of
// /checkpoint/output (scalars: no dataset, so no axis to label).
#include <string>

#include "common/errors.h"
#include "common/h5.h"
#include "simulate/run_dem_loop.h"

namespace fbmr {
namespace {

// Attribute names: PREFIX cylinder, plate, lid (dem::Wall order), then gas, each _force_z_sum_n.
constexpr const char* c_forceNames[dem::wallCount + 1] = {"cylinder", "plate", "lid", "gas"};

void saveForceSums(hid_t g, const std::string& prefix, const AxialForceSums& f) {
  for (int w = 0; w <= dem::wallCount; ++w)
    h5::writeAttribute(g, prefix + c_forceNames[w] + "_force_z_sum_n", w < dem::wallCount ? f.wall_N[w] : f.external_N);
  h5::writeAttribute(g, prefix + "steps", static_cast<std::int64_t>(f.steps));
}

AxialForceSums readForceSums(hid_t g, const std::string& prefix, const std::string& file) {
  AxialForceSums f;
  for (int w = 0; w <= dem::wallCount; ++w) {
    const double sum = h5::readDoubleAttribute(g, prefix + c_forceNames[w] + "_force_z_sum_n", file);
    (w < dem::wallCount ? f.wall_N[w] : f.external_N) = sum;
  }
  const std::int64_t steps = h5::readIntAttribute(g, prefix + "steps", file);
  if (steps < 0) throw IoError(file + ": /checkpoint/output " + prefix + "steps = " + std::to_string(steps));
  f.steps = static_cast<std::uint64_t>(steps);
  return f;
}

}  // namespace

void DemRunLoop::saveCheckpoint(hid_t g) const {
  saveForceSums(g, "frame_", frameForces_);
  saveForceSums(g, "summary_", averages_.forces);
  h5::writeAttribute(g, "summary_pressure_drop_sum_pa", averages_.pressureDrop_pa);
  h5::writeAttribute(g, "summary_inlet_mass_flow_sum_kg_s", averages_.inletMassFlow_kg_s);
  h5::writeAttribute(g, "summary_samples", static_cast<std::int64_t>(averages_.samples));
}

void DemRunLoop::restoreCheckpoint(hid_t g, const std::string& file) {
  frameForces_ = readForceSums(g, "frame_", file);
  averages_.forces = readForceSums(g, "summary_", file);
  averages_.pressureDrop_pa = h5::readDoubleAttribute(g, "summary_pressure_drop_sum_pa", file);
  averages_.inletMassFlow_kg_s = h5::readDoubleAttribute(g, "summary_inlet_mass_flow_sum_kg_s", file);
  const std::int64_t samples = h5::readIntAttribute(g, "summary_samples", file);
  if (samples < 0) throw IoError(file + ": /checkpoint/output summary_samples = " + std::to_string(samples));
  averages_.samples = static_cast<std::uint64_t>(samples);
}

}  // namespace fbmr
