// Progress lines on stderr for long runs: simulated time, rate, ETA (docs/README.md).
// Prints at most every interval_s of wall time, and nothing for runs shorter than that.
#pragma once

#include <chrono>
#include <string>

namespace fbmr {

class ProgressReporter {
 public:
  // total: the amount of work (simulated seconds, messages, ...) that makes 100 %; NaN when
  // unknown (a stream): then no percentage or ETA is shown. rateUnit labels the rate of the
  // `steps` count given to update ("steps/s", "messages/s").
  ProgressReporter(std::string stage, std::string unit, double total, std::string rateUnit, double interval_s = 2.0);
  // done: work done so far; steps: count behind the rate (steps, messages); extra: appended text.
  void update(double done, double steps, const std::string& extra = "");
  // Final line (always printed if any progress line was printed, or if forced).
  void finish(double steps, const std::string& extra = "", bool force = false);
  double elapsed_s() const;
  // The work already done when this reporter started (a restart's simulated time): the ETA is
  // then the rate since the start applied to what is left.
  void startAt(double done) noexcept { startDone_ = done; }

 private:
  std::string line(double done, double steps, const std::string& extra) const;
  std::string stage_, unit_, rateUnit_;
  double total_, interval_s_, startDone_ = 0.0;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

std::string formatDuration(double seconds);

}  // namespace fbmr
