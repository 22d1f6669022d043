#include "simulate/output/output_schedule.h"

#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/format.h"
#include "common/scene.h"
#include "common/study.h"

namespace fbmr {

namespace {

// The member's block of the study's averages * nz excitations (common/study.h), its windows
// numbered by their global excitation index and started one excitation interval apart from
// settle_s on (a member's run is its own).
MrWindowLayout mrLayout(const Scene& scene, double settle_s) {
  MrWindowLayout m;
  m.excitationInterval_s = scene.getDouble("mr.excitation_interval_s");
  m.sampleInterval_s = scene.getDouble("mr.sample_interval_s");
  const double window = scene.getDouble("mr.window_s");
  const double samples = window / m.sampleInterval_s;
  if (std::abs(samples - std::round(samples)) > 1e-6 * samples)
    throw InputError(scene.where("mr.window_s") + " = " + formatNumber(window) +
                     ": must be a whole number of mr.sample_interval_s = " + formatNumber(m.sampleInterval_s));
  m.samplesPerWindow = static_cast<std::uint32_t>(std::llround(samples)) + 1;
  if (window >= m.excitationInterval_s)
    throw InputError(scene.where("mr.window_s") + " = " + formatNumber(window) +
                     ": must be shorter than mr.excitation_interval_s = " + formatNumber(m.excitationInterval_s));
  const auto scheduled = static_cast<std::uint64_t>(scene.getInt("mr.averages") * scene.getInt("map.nz"));
  const StudyMember member = StudyMember::fromScene(scene);
  const ScheduleShare share = shareOf(scheduled, member);
  if (share.count == 0)
    throw InputError(scene.where("study.members") + " = " + std::to_string(member.members) +
                     ": more members than the " + std::to_string(scheduled) +
                     " excitations (mr.averages x map.nz) to share");
  m.firstWindow = static_cast<std::uint32_t>(share.first);
  m.windows = static_cast<std::uint32_t>(share.count);
  m.firstExcitation_s = settle_s;
  return m;
}

}  // namespace

OutputSchedule OutputSchedule::fromScene(const Scene& scene) {
  OutputSchedule s;
  s.settle_s_ = scene.getDouble("run.settle_s");
  if (scene.hasTable("mr")) s.mr_ = mrLayout(scene, s.settle_s_);
  double duration = scene.getDouble("run.duration_s");
  const bool stopAfterMr = scene.getBool("run.stop_after_mr");
  if (stopAfterMr) {
    if (!s.mr_)
      throw InputError(scene.where("run.stop_after_mr") +
                       " = true: the scene has no [mr] table, so no excitation to stop after");
    duration = s.mr_->end_s();
  }
  if (s.settle_s_ > duration)
    throw InputError(scene.where("run.settle_s") + " = " + formatNumber(s.settle_s_) +
                     ": must not exceed run.duration_s = " + formatNumber(duration));
  s.duration_s_ = duration;
  s.frameInterval_s_ = scene.getDouble("output.frames.interval_s");
  // A small tolerance so that duration = settle + k * interval includes frame k.
  const double frames = std::floor((duration - s.settle_s_) / s.frameInterval_s_ + 1e-9) + 1;
  if (!(frames <= 1e15))
    throw InputError(scene.where("output.frames.interval_s") + " = " + formatNumber(s.frameInterval_s_) + ": gives " +
                     formatNumber(frames) + " frames over the run, more than can be counted");
  s.frames_ = static_cast<std::uint64_t>(frames);
  if (s.mr_ && !stopAfterMr && s.mr_->end_s() > duration * (1 + 1e-12))
    throw InputError(scene.where("run.duration_s") + " = " + formatNumber(duration) + ": too short for " +
                     std::to_string(s.mr_->windows) + " excitations (windows " + std::to_string(s.mr_->firstWindow) +
                     " to " + std::to_string(s.mr_->endWindow() - 1) + " of mr.averages x map.nz); needs at least " +
                     formatNumber(s.mr_->end_s()) + " s (or run.stop_after_mr = true)");
  if (s.mr_) s.nextWindow_ = s.mr_->firstWindow;
  return s;
}

std::optional<OutputEvent> OutputSchedule::next() {
  std::optional<double> frameTime, sampleTime;
  if (nextFrame_ < frames_) frameTime = settle_s_ + nextFrame_ * frameInterval_s_;
  if (mr_ && nextWindow_ < mr_->endWindow()) sampleTime = mr_->sampleTime_s(nextWindow_, nextSample_);
  if (frameTime && (!sampleTime || *frameTime <= *sampleTime)) {
    ++nextFrame_;
    return OutputEvent{OutputEvent::Kind::frame, *frameTime};
  }
  if (!sampleTime) return std::nullopt;
  OutputEvent e{OutputEvent::Kind::mrSample, *sampleTime, nextWindow_, nextSample_};
  if (++nextSample_ == mr_->samplesPerWindow) {
    nextSample_ = 0;
    ++nextWindow_;
  }
  return e;
}

double OutputSchedule::lastEventTime_s() const noexcept {
  double t = settle_s_ + (frames_ - 1) * frameInterval_s_;
  if (mr_) t = std::max(t, mr_->end_s());
  return t;
}

}  // namespace fbmr
