// Events that fall on time steps (docs/style.md practice 6: a trigger object, not `step % n` in the
// loop): the DEM loop's checkpoints (--checkpoint-interval-s) and its progress lines.
#pragma once

#include <cstdint>

namespace fbmr {

// Fires at every step that is a whole multiple of its period; a default one never fires.
class StepTrigger {
 public:
  StepTrigger() = default;
  // period_steps 0: never fires.
  explicit StepTrigger(std::uint64_t period_steps) noexcept : period_steps_(period_steps) {}
  bool firesAt(std::uint64_t step) const noexcept { return period_steps_ != 0 && step % period_steps_ == 0; }

 private:
  std::uint64_t period_steps_ = 0;
};

// A StepTrigger whose event may have to wait (a checkpoint is never taken inside an mr window,
// docs/stream.md "Checkpoints"): from a step where it fires the event is due, and it is taken at
// the first step, that one included, where nothing holds it back. One event however long it waits,
// even over several periods.
class DeferredStepTrigger {
 public:
  DeferredStepTrigger() = default;
  explicit DeferredStepTrigger(StepTrigger every) noexcept : every_(every) {}
  // Called once after each step: true when the event is taken at `step` (it is then no longer due).
  bool takeAt(std::uint64_t step, bool heldBack) noexcept {
    due_ = due_ || every_.firesAt(step);
    if (!due_ || heldBack) return false;
    due_ = false;
    return true;
  }

 private:
  StepTrigger every_;
  bool due_ = false;
};

}  // namespace fbmr
