// The whole acquisition from a stream of `mr` samples (docs/mr-sequence.md; paper section 3.3):
// checks each message against the scene (samples per window, sample interval, window and
// sample order, particle count), feeds the window integrator, and at the end of every window
// adds its line (chosen by the phase-encode order) to the three flow accumulators. A window's
// index is its excitation in the study's schedule of averages * nz (common/study.h): the member
// acquires the windows of its block, and windows outside it are counted and ignored.
#pragma once

#include <cstdint>

#include "common/message.h"
#include "mrsim/kspace.h"
#include "mrsim/phase_order.h"
#include "mrsim/sequence.h"
#include "mrsim/window_integrator.h"

namespace fbmr::mr {

class Acquisition {
 public:
  // origin names the stream in error messages.
  Acquisition(const SequenceParams& params, std::string origin);

  // One `mr` message. InputError if the stream's layout does not match the scene, ProtocolError
  // if windows or samples arrive out of order.
  void add(const SnapshotView& message);
  // The excitations this member acquires: its block of the averages * nz schedule.
  std::uint64_t required() const noexcept { return share_.count; }
  const ScheduleShare& share() const noexcept { return share_; }
  std::uint64_t done() const noexcept { return stats_.excitations; }
  bool complete() const noexcept { return done() >= share_.count; }
  std::uint64_t ignoredWindows() const noexcept { return ignoredWindows_; }
  // InputError naming the stream if not every window of the block arrived.
  void checkComplete() const;

  const KSpace& kspace() const noexcept { return kspace_; }
  const AcquisitionStats& stats() const noexcept { return stats_; }
  const WindowLayout& layout() const noexcept { return layout_; }
  bool insideWindow() const noexcept { return inWindow_; }

 private:
  friend struct AcquisitionStateAccess;  // checkpoints (acquisition_state.cpp)
  void checkLayout(const MessageHeader& h) const;

  const SequenceParams& p_;
  std::string origin_;
  WindowLayout layout_;
  PhaseEncodeOrder order_;
  WindowIntegrator integrator_;
  KSpace kspace_;
  AcquisitionStats stats_;
  ScheduleShare share_;
  std::uint64_t ignoredWindows_ = 0;
  bool inWindow_ = false;
  bool ignoring_ = false;
  std::uint32_t window_ = 0;      // window index being received
  std::uint32_t nextSample_ = 0;  // sample index expected next
  bool started_ = false;
};

}  // namespace fbmr::mr
