#include "simulate/output/output_schedule.h"

#include <cmath>
#include <string>

#include "common/errors.h"
#include "common/format.h"
#include "common/scene.h"

namespace fbmr {

OutputSchedule OutputSchedule::fromScene(const Scene& scene) {
  OutputSchedule s;
  const double duration = scene.getDouble("run.duration_s");
  s.settle_s_ = scene.getDouble("run.settle_s");
  if (s.settle_s_ > duration)
    throw InputError(scene.where("run.settle_s") + " = " + formatNumber(s.settle_s_) +
                     ": must not exceed run.duration_s = " + formatNumber(duration));
  s.frameInterval_s_ = scene.getDouble("output.frames.interval_s");
  // A small tolerance so that duration = settle + k * interval includes frame k.
  s.frames_ = static_cast<std::uint64_t>(std::floor((duration - s.settle_s_) / s.frameInterval_s_ + 1e-9)) + 1;

  if (scene.hasTable("mr")) {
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
    m.windows = static_cast<std::uint32_t>(scene.getInt("mr.averages") * scene.getInt("map.nz"));
    m.firstExcitation_s = s.settle_s_;
    const double needed = m.windowStart_s(m.windows - 1) + window;
    if (needed > duration * (1 + 1e-12))
      throw InputError(scene.where("run.duration_s") + " = " + formatNumber(duration) + ": too short for " +
                       std::to_string(m.windows) + " excitations (mr.averages x map.nz); needs at least " +
                       formatNumber(needed) + " s");
    s.mr_ = m;
  }
  return s;
}

std::optional<OutputEvent> OutputSchedule::next() {
  std::optional<double> frameTime, sampleTime;
  if (nextFrame_ < frames_) frameTime = settle_s_ + nextFrame_ * frameInterval_s_;
  if (mr_ && nextWindow_ < mr_->windows) sampleTime = mr_->sampleTime_s(nextWindow_, nextSample_);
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
  if (mr_) t = std::max(t, mr_->sampleTime_s(mr_->windows - 1, mr_->samplesPerWindow - 1));
  return t;
}

}  // namespace fbmr
