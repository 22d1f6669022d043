// When output happens (docs/style.md practice 6: a trigger object, not `step % n` in the loop).
//
// Frames: at t = settle_s + j * frames.interval_s, j = 0, 1, ... while t <= duration_s.
// MR windows ([mr] present): the member's block [k0, k0 + n) of the study's mr.averages * map.nz
// excitations (all of them with one member; common/study.h), window k starting at
// t_k = settle_s + (k - k0) * mr.excitation_interval_s, each with S = round(window_s / sample_interval_s) + 1
// samples at t_k + s * sample_interval_s (339 samples over 0 .. 3.38 ms by default). With
// run.stop_after_mr the run ends with the last window instead of at run.duration_s.
// The events come out merged in time order, a frame first when a frame and a sample coincide.
#pragma once

#include <cstdint>
#include <optional>

namespace fbmr {

class Scene;

struct OutputEvent {
  enum class Kind { frame, mrSample } kind;
  double time_s;
  std::uint32_t window = 0;  // mrSample
  std::uint32_t sample = 0;  // mrSample
};

struct MrWindowLayout {
  std::uint32_t firstWindow = 0;  // global excitation index of the first window (the member's block)
  std::uint32_t windows = 0;      // windows in the block
  std::uint32_t samplesPerWindow = 0;
  double excitationInterval_s = 0.0;
  double sampleInterval_s = 0.0;
  double firstExcitation_s = 0.0;

  std::uint32_t endWindow() const noexcept { return firstWindow + windows; }
  // k: a global excitation index in [firstWindow, endWindow()).
  double windowStart_s(std::uint32_t k) const noexcept {
    return firstExcitation_s + (k - firstWindow) * excitationInterval_s;
  }
  double sampleTime_s(std::uint32_t k, std::uint32_t s) const noexcept {
    return windowStart_s(k) + s * sampleInterval_s;
  }
  // The end of the last window (its last sample).
  double end_s() const noexcept { return sampleTime_s(endWindow() - 1, samplesPerWindow - 1); }
};

class OutputSchedule {
 public:
  // Validates the timing keys together (window fits its interval, run long enough for every
  // excitation) and throws InputError naming the key and the bound.
  static OutputSchedule fromScene(const Scene& scene);

  std::optional<OutputEvent> next();  // nullopt after the last event
  std::uint64_t frameCount() const noexcept { return frames_; }
  const std::optional<MrWindowLayout>& mr() const noexcept { return mr_; }
  double lastEventTime_s() const noexcept;
  // The run's end: run.duration_s, or the end of the last window with run.stop_after_mr.
  double duration_s() const noexcept { return duration_s_; }

 private:
  double settle_s_ = 0, frameInterval_s_ = 0, duration_s_ = 0;
  std::uint64_t frames_ = 0, nextFrame_ = 0;
  std::optional<MrWindowLayout> mr_;
  std::uint32_t nextWindow_ = 0, nextSample_ = 0;
};

}  // namespace fbmr
