#include "simulate/frame_fields.h"

#include <limits>

#include "common/errors.h"
#include "common/scene.h"
#include "simulate/coupling/fluid_coupling.h"
#include "simulate/fluid/cell_corners.h"

namespace fbmr {

FrameFieldChoice FrameFieldChoice::fromScene(const Scene& scene) {
  FrameFieldChoice c;
  c.angularVelocity = scene.getBool("output.frames.angular_velocity");
  c.contactForce = scene.getBool("output.frames.contact_force");
  c.gasForce = scene.getBool("output.frames.gas_force");
  c.gas = scene.getBool("output.frames.gas");
  if (!scene.hasTable("fluid"))
    for (const char* key : {"output.frames.gas_force", "output.frames.gas"})
      if (scene.getBool(key))
        throw InputError(scene.where(key) + " = true: the scene has no [fluid] table, so the run computes no gas");
  return c;
}

FrameFieldRecorder::FrameFieldRecorder(const FrameFieldChoice& choice, SnapshotFileWriter& recorder,
                                       const coupling::FluidCoupling* gas, double gravity_m_s2)
    : choice_(choice), recorder_(recorder), gas_(gas), gravity_m_s2_(gravity_m_s2) {
  if ((choice_.gas || choice_.gasForce) && !gas_) throw std::logic_error("gas frame fields need the coupling");
  if (choice_.gas) recorder_.writeGasGrid(fluid::cellCorners(gas_->grid()));
}

namespace {
// Row i of three component arrays into slot id[i] of an (N, 3) array.
template <class X>
void scatter(const dem::ParticleState& s, const X& x, const X& y, const X& z, std::vector<double>& out) {
  out.resize(3 * s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t k = s.id[i];
    out[3 * k] = x[i], out[3 * k + 1] = y[i], out[3 * k + 2] = z[i];
  }
}
}  // namespace

void FrameFieldRecorder::record(const dem::ParticleState& s) {
  std::vector<FrameField> fields;
  const std::size_t n = s.size();
  if (choice_.angularVelocity) {
    scatter(s, s.angularVelocity.x, s.angularVelocity.y, s.angularVelocity.z, angularVelocity_);
    fields.push_back({"angular_velocity", "rad/s", false, 3, angularVelocity_});
  }
  // Before the first step of a run that did not restart no step has computed forces or the
  // particles' voidage: those fields are NaN there (as the step-computed /diagnostics are).
  const bool stepped = s.historyDepth > 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // The fluid force the last step added (the coupling's held force), rows as in the state.
  const dem::ParticleForces held = gas_ ? gas_->heldForce() : dem::ParticleForces{};
  const bool fluid = held.x_N.size() == n;
  if (choice_.gasForce) {
    if (fluid && stepped)
      scatter(s, held.x_N, held.y_N, held.z_N, gasForce_);
    else
      gasForce_.assign(3 * n, stepped ? 0.0 : nan);
    fields.push_back({"gas_force", "N", false, 3, gasForce_});
  }
  if (choice_.contactForce && !stepped) {
    contactForce_.assign(3 * n, nan);
    fields.push_back({"contact_force", "N", false, 3, contactForce_});
  } else if (choice_.contactForce) {
    // The last step's acceleration is a = F / m - g e_z with F = contacts (pairs and walls) + the
    // fluid force, so the contacts' force is m (a + g e_z) - F_fluid (to round-off).
    contactForce_.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = s.id[i];
      const double m = s.mass[i];
      contactForce_[3 * k] = m * s.accel1.x[i] - (fluid ? held.x_N[i] : 0.0);
      contactForce_[3 * k + 1] = m * s.accel1.y[i] - (fluid ? held.y_N[i] : 0.0);
      contactForce_[3 * k + 2] = m * (s.accel1.z[i] + gravity_m_s2_) - (fluid ? held.z_N[i] : 0.0);
    }
    fields.push_back({"contact_force", "N", false, 3, contactForce_});
  }
  if (choice_.gas) {
    const fluid::GasSolver& g = gas_->gas();
    const std::size_t cells = gas_->grid().cellCount();
    voidage_.resize(cells);
    pressure_.resize(cells);
    gasVelocity_.resize(3 * cells);
    for (std::size_t c = 0; c < cells; ++c) {
      voidage_[c] = stepped ? g.voidage(c) : nan;
      pressure_[c] = g.pressure(c);
      const auto u = g.velocity(c);
      gasVelocity_[3 * c] = u.x, gasVelocity_[3 * c + 1] = u.y, gasVelocity_[3 * c + 2] = u.z;
    }
    fields.push_back({"gas_voidage", "1", true, 1, voidage_});
    fields.push_back({"gas_pressure", "Pa", true, 1, pressure_});
    fields.push_back({"gas_velocity", "m/s", true, 3, gasVelocity_});
  }
  recorder_.appendFrameFields(fields);
}

}  // namespace fbmr
