#include "simulate/run_dem_loop.h"

#include <cmath>
#include <string>
#include <utility>

#include "common/format.h"

namespace fbmr {

using namespace dem;

namespace {

// Interleaves the SoA state into message arrays (N x 3, N) in particle-id order, so that every
// message of a run (and of its restarts) lists the particles in the same order.
void pack(const ParticleState& s, std::vector<double>& position, std::vector<double>& velocity,
          std::vector<double>& radius) {
  const std::size_t n = s.size();
  position.resize(3 * n);
  velocity.resize(3 * n);
  radius.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = s.id[i];
    position[3 * k] = s.position.x[i];
    position[3 * k + 1] = s.position.y[i];
    position[3 * k + 2] = s.position.z[i];
    velocity[3 * k] = s.velocity.x[i];
    velocity[3 * k + 1] = s.velocity.y[i];
    velocity[3 * k + 2] = s.velocity.z[i];
    radius[k] = s.radius[i];
  }
}

// The progress line is offered to the reporter (which prints at most one every 2 s of wall time)
// every this many steps, so the step loop reads the clock and formats the line that much less.
constexpr std::uint64_t c_progressCheckSteps = 64;

}  // namespace

DemRunLoop::DemRunLoop(StageEnv& env, DemSystem& sys, coupling::FluidCoupling* gas, StageOutputs& out,
                       FrameFieldRecorder* frameFields, const DemRunPlan& plan, double bedRadius_m, SaveCheckpoint save)
    : env_(env),
      sys_(sys),
      gas_(gas),
      out_(out),
      frameFields_(frameFields),
      plan_(plan),
      bedRadius_m_(bedRadius_m),
      save_(std::move(save)),
      checkpoints_(plan.checkpointEvery),
      progressLines_(c_progressCheckSteps),
      progress_(env.name(), "t [s]", plan.lastStep * sys.config().timeStep_s, "steps/s") {
  progress_.startAt(static_cast<double>(plan.firstStep) * sys.config().timeStep_s);  // (0 unless restarted)
}

void DemRunLoop::run(OutputSchedule& schedule, ResumedStream& resumed) {
  const double dt = sys_.config().timeStep_s;
  beforeStepEvents_ = out_.stream.position();
  while (auto e = schedule.next()) {
    const auto target = static_cast<std::uint64_t>(std::llround(e->time_s / dt));
    if (target < plan_.firstStep) {  // before the restart point: sent by the interrupted run
      resumed.skip(*e);
      continue;
    }
    if (target > plan_.lastStep) break;
    resumed.check();
    advanceTo(target);
    emit(*e, schedule, target);
  }
  advanceTo(plan_.lastStep);
}

void DemRunLoop::advanceTo(std::uint64_t target) {
  while (sys_.state().step < target) {
    throwIfStopRequested(env_.name());
    sys_.step();
    frameForces_.add(sys_.lastForceTotals());
    afterStep();
  }
}

void DemRunLoop::afterStep() {
  const std::uint64_t k = sys_.state().step;
  if (checkpoints_.takeAt(k, out_.stream.insideMrWindow()))
    publishCheckpoint(out_, env_, sys_.state().time_s, k, plan_.checkpointPath, save_);
  if (gas_ && sys_.state().time_s >= plan_.settle_s) averages_.add(*gas_, sys_.lastForceTotals());
  if (progressLines_.firesAt(k)) reportProgress();
}

void DemRunLoop::reportProgress() {
  const auto& st = sys_.lastContacts();
  std::string gasPart;
  if (gas_) {
    const auto& cd = gas_->diagnostics();
    gasPart = ", dP " + formatted("%.1f", cd.bedPressureDrop_pa) + " Pa, eps " +
              formatted("%.2f", cd.voidage.minVoidage) + "-" + formatted("%.2f", cd.voidage.maxVoidage);
  }
  progress_.update(sys_.state().time_s, static_cast<double>(sys_.state().step - plan_.firstStep),
                   "max overlap " + formatted("%.3g", 100 * st.maxOverlapFraction) + " % d, " +
                       formatted("%.2f", 2.0 * st.pairContacts / sys_.state().size()) + " contacts/particle" + gasPart);
}

void DemRunLoop::emit(const OutputEvent& e, const OutputSchedule& schedule, std::uint64_t step) {
  if (step != firstEventStep_) {
    beforeStepEvents_ = out_.stream.position();
    firstEventStep_ = step;
  }
  if (out_.takes(e)) {
    pack(sys_.state(), position_, velocity_, radius_);
    emitEvent(out_.stream, e, schedule, sys_.state().time_s, position_, velocity_, radius_);
  } else {
    out_.skip(e, schedule);
  }
  if (e.kind != OutputEvent::Kind::frame) return;
  if (frameFields_) frameFields_->record(sys_.state());
  if (out_.recorder) recordDiagnostics();
  frameForces_ = {};
}

void DemRunLoop::recordDiagnostics() {
  const DemDiagnostics d = sys_.diagnostics();
  const double steps = static_cast<double>(sys_.state().step - plan_.firstStep);
  const FrameDiagnosticsSource source{sys_.state(),
                                      d,
                                      frameForces_,
                                      gas_,
                                      bedRadius_m_,
                                      steps / progress_.elapsed_s(),
                                      sys_.state().step != plan_.firstStep};
  out_.recorder->appendDiagnostics(frameDiagnostics(source));
}

}  // namespace fbmr
