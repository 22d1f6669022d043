// DemRunLoop's part of a checkpoint (docs/formats.md, "State files and checkpoints"): the axial
// force sums of the frame under way and the summary's running sums, in /checkpoint/output.
#include <string>

#include "common/errors.h"
#include "common/h5.h"
#include "simulate/run_dem_loop.h"

namespace fbmr {
namespace {

void saveForceSums(hid_t g, const std::string& prefix, const AxialForceSums& f) {
  h5::writeDoubles(g, prefix + "wall_force_z_sum", {dem::wallCount}, f.wall_N, "N");
  h5::writeDoubles(g, prefix + "gas_force_z_sum", {1}, &f.external_N, "N");
  h5::writeAttribute(g, prefix + "steps", static_cast<std::int64_t>(f.steps));
}

AxialForceSums readForceSums(hid_t g, const std::string& prefix, const std::string& file) {
  AxialForceSums f;
  const std::vector<double> wall = h5::readDoubles(g, prefix + "wall_force_z_sum", file);
  const std::vector<double> gas = h5::readDoubles(g, prefix + "gas_force_z_sum", file);
  const std::int64_t steps = h5::readIntAttribute(g, prefix + "steps", file);
  if (wall.size() != dem::wallCount || gas.size() != 1 || steps < 0)
    throw IoError(file + ": /checkpoint/output/" + prefix + "*: not " + std::to_string(dem::wallCount) +
                  " wall sums, one gas sum and a step count");
  for (int w = 0; w < dem::wallCount; ++w) f.wall_N[w] = wall[w];
  f.external_N = gas[0];
  f.steps = static_cast<std::uint64_t>(steps);
  return f;
}

}  // namespace

void DemRunLoop::saveCheckpoint(hid_t g) const {
  saveForceSums(g, "frame_", frameForces_);
  saveForceSums(g, "summary_", averages_.forces);
  h5::writeDoubles(g, "summary_pressure_drop_sum", {1}, &averages_.pressureDrop_pa, "Pa");
  h5::writeDoubles(g, "summary_inlet_mass_flow_sum", {1}, &averages_.inletMassFlow_kg_s, "kg/s");
  h5::writeAttribute(g, "summary_samples", static_cast<std::int64_t>(averages_.samples));
}

void DemRunLoop::restoreCheckpoint(hid_t g, const std::string& file) {
  frameForces_ = readForceSums(g, "frame_", file);
  averages_.forces = readForceSums(g, "summary_", file);
  const std::vector<double> dp = h5::readDoubles(g, "summary_pressure_drop_sum", file);
  const std::vector<double> inlet = h5::readDoubles(g, "summary_inlet_mass_flow_sum", file);
  const std::int64_t samples = h5::readIntAttribute(g, "summary_samples", file);
  if (dp.size() != 1 || inlet.size() != 1 || samples < 0)
    throw IoError(file + ": /checkpoint/output/summary_*: not one pressure drop sum, one inlet flow sum and a count");
  averages_.pressureDrop_pa = dp[0];
  averages_.inletMassFlow_kg_s = inlet[0];
  averages_.samples = static_cast<std::uint64_t>(samples);
}

}  // namespace fbmr
