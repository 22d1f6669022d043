// FluidCoupling's checkpoint (docs/formats.md, "State files and checkpoints"): in its group the
// coupling's counters, the per-particle forces held between refreshes, the voidage ramp and the
// refresh positions; the gas and the drag exchange in subgroups of their own.
#include <string>

#include "common/errors.h"
#include "common/h5_rows.h"
#include "simulate/coupling/fluid_coupling.h"

namespace fbmr::coupling {

void FluidCoupling::saveCheckpoint(hid_t g) const {
  const std::size_t n = heldForce_.size(), rampCells = epsNext_.size();
  h5::writeAttribute(g, "calls", static_cast<std::int64_t>(calls_));
  h5::writeAttribute(g, "drag_voidage_clips", static_cast<std::int64_t>(diag_.dragVoidageClips));
  h5::writeAttribute(g, "particles", static_cast<std::int64_t>(n));
  if (n > 0) {
    // The force handing on the drag response's impulse: zeros without the response.
    dem::Vec3Array correction = correctionForce_;
    if (correction.size() != n) correction.resize(n);
    h5::writeRows3(g, "drag_force", dragForce_.x, dragForce_.y, dragForce_.z, "N");
    h5::writeRows3(g, "pressure_gradient_force", pressureForce_.x, pressureForce_.y, pressureForce_.z, "N");
    h5::writeRows3(g, "response_return_force", correction.x, correction.y, correction.z, "N");
    h5::writeRows3(g, "refresh_position", refreshPosition_.x, refreshPosition_.y, refreshPosition_.z, "m");
    h5::writeIndexScale(g, "row", n);
    h5::writeComponentScale(g);
    for (const char* name : {"drag_force", "pressure_gradient_force", "response_return_force", "refresh_position"})
      h5::attachDimensionScales(g, name, {"row", "component"});
  }
  if (rampCells > 0) {
    h5::writeDoubles(g, "voidage_previous", {rampCells}, epsPrevious_.data(), "1");
    h5::writeDoubles(g, "voidage_next", {rampCells}, epsNext_.data(), "1");
    h5::writeIndexScale(g, "cell", rampCells);
    for (const char* name : {"voidage_previous", "voidage_next"}) h5::attachDimensionScales(g, name, {"cell"});
  }
  gas_->save(h5::createGroup(g, "gas").get());
  exchange_.save(h5::createGroup(g, "drag_exchange").get());
}

void FluidCoupling::restoreCheckpoint(hid_t g, const std::string& file) {
  gas_->restore(h5::openGroup(g, "gas", file).get(), file);
  exchange_.restore(h5::openGroup(g, "drag_exchange", file).get(), file);
  calls_ = static_cast<std::uint64_t>(h5::readIntAttribute(g, "calls", file));
  diag_.dragVoidageClips = static_cast<std::uint64_t>(h5::readIntAttribute(g, "drag_voidage_clips", file));
  const std::int64_t particles = h5::readIntAttribute(g, "particles", file);
  if (particles < 0) throw IoError(file + ": /checkpoint/coupling particles = " + std::to_string(particles));
  const auto n = static_cast<std::size_t>(particles);
  for (auto* v : {&dragForce_, &pressureForce_, &correctionForce_, &refreshPosition_, &heldForce_}) v->resize(n);
  if (n > 0) {
    h5::readRows3(g, "drag_force", n, file, dragForce_.x, dragForce_.y, dragForce_.z);
    h5::readRows3(g, "pressure_gradient_force", n, file, pressureForce_.x, pressureForce_.y, pressureForce_.z);
    h5::readRows3(g, "response_return_force", n, file, correctionForce_.x, correctionForce_.y, correctionForce_.z);
    h5::readRows3(g, "refresh_position", n, file, refreshPosition_.x, refreshPosition_.y, refreshPosition_.z);
  }
  const std::size_t cells = grid_->cellCount();
  const bool ramp = h5::exists(g, "voidage_next");
  epsPrevious_ = ramp ? h5::readRows(g, "voidage_previous", cells, file) : std::vector<double>{};
  epsNext_ = ramp ? h5::readRows(g, "voidage_next", cells, file) : std::vector<double>{};
  for (std::size_t i = 0; i < n; ++i) {  // (the same sums as at the refresh: the same bits)
    heldForce_.x[i] = dragForce_.x[i] + pressureForce_.x[i];
    heldForce_.y[i] = dragForce_.y[i] + pressureForce_.y[i];
    heldForce_.z[i] = dragForce_.z[i] + pressureForce_.z[i];
    if (!dragResponds()) continue;
    heldForce_.x[i] += correctionForce_.x[i];
    heldForce_.y[i] += correctionForce_.y[i];
    heldForce_.z[i] += correctionForce_.z[i];
  }
  if (!dragResponds()) correctionForce_ = {};
  // The weights, and the gas's share of the drag, are rebuilt from the refresh positions at the
  // next forces().
  weightsFromCheckpoint_ = true;
}

}  // namespace fbmr::coupling
