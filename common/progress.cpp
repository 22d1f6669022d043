#include "common/progress.h"

#include <cmath>
#include <cstdio>

#include "common/stderr_line.h"

namespace fbmr {

std::string formatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else
    std::snprintf(buf, sizeof buf, "%.0fh%02.0fm", std::floor(s / 3600), std::floor(std::fmod(s, 3600) / 60));
  return buf;
}

ProgressReporter::ProgressReporter(std::string stage, std::string unit, double total, std::string rateUnit,
                                   double interval_s)
    : stage_(std::move(stage)),
      unit_(std::move(unit)),
      rateUnit_(std::move(rateUnit)),
      total_(total),
      interval_s_(interval_s),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double ProgressReporter::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string ProgressReporter::line(double done, double steps, const std::string& extra) const {
  const double t = elapsed_s();
  const double rate = t > 0 ? steps / t : 0;
  const double eta = done > startDone_ ? t * (total_ - done) / (done - startDone_) : NAN;
  char buf[256];
  if (!std::isfinite(total_)) {  // open-ended work (a stream of unknown length)
    std::snprintf(buf, sizeof buf, "%s: %s %.6g, %.3g %s, elapsed %s", stage_.c_str(), unit_.c_str(), done, rate,
                  rateUnit_.c_str(), formatDuration(t).c_str());
    return std::string(buf) + (extra.empty() ? "" : ", " + extra);
  }
  std::snprintf(buf, sizeof buf, "%s: %s %.4g / %.4g (%.1f %%), %.3g %s, elapsed %s, ETA %s", stage_.c_str(),
                unit_.c_str(), done, total_, total_ > 0 ? 100.0 * done / total_ : 0.0, rate, rateUnit_.c_str(),
                formatDuration(t).c_str(), formatDuration(eta).c_str());
  return std::string(buf) + (extra.empty() ? "" : ", " + extra);
}

void ProgressReporter::update(double done, double steps, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  last_ = now;
  printed_ = true;
  writeStderrLine(line(done, steps, extra));
}

void ProgressReporter::finish(double steps, const std::string& extra, bool force) {
  if (!printed_ && !force) return;
  writeStderrLine(line(std::isfinite(total_) ? total_ : steps, steps, extra) + " (done)");
}

}  // namespace fbmr
