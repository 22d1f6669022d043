#include "mrsim/acquisition.h"

#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace fbmr::mr {

Acquisition::Acquisition(const SequenceParams& params, std::string origin)
    : p_(params),
      origin_(std::move(origin)),
      layout_(WindowLayout::build(params)),
      order_(params.order, params.grid.nz, params.seed),
      integrator_(params, layout_),
      kspace_(params.grid.nx, params.grid.nz, params.flowGradient_T_m),
      share_(params.share()) {}

void Acquisition::checkLayout(const MessageHeader& h) const {
  if (h.samplesPerWindow != static_cast<std::uint32_t>(layout_.samples)) {
    std::ostringstream s;
    s << origin_ << ": the stream has " << h.samplesPerWindow << " samples per window, the scene expects "
      << layout_.samples << " (mr.window_s / mr.sample_interval_s + 1); use the scene of the run that published it";
    throw InputError(s.str());
  }
  if (!(std::abs(h.sampleInterval_s - p_.sampleInterval_s) <= 1e-9 * p_.sampleInterval_s)) {
    std::ostringstream s;
    s << origin_ << ": the stream's sample interval is " << h.sampleInterval_s
      << " s, the scene's mr.sample_interval_s is " << p_.sampleInterval_s << " s";
    throw InputError(s.str());
  }
}

void Acquisition::add(const SnapshotView& m) {
  const MessageHeader& h = m.header;
  checkLayout(h);
  if (m.position.size() != 3 * h.particleCount)
    throw ProtocolError(origin_ + ": mr message " + std::to_string(h.sequence) + " has " +
                        std::to_string(m.position.size()) + " position values for " + std::to_string(h.particleCount) +
                        " particles");
  if (h.sampleIndex == 0) {
    if (inWindow_)
      throw ProtocolError(origin_ + ": window " + std::to_string(window_) + " ended after " +
                          std::to_string(nextSample_) + " of " + std::to_string(layout_.samples) + " samples");
    if (started_ && h.windowIndex != window_ + 1)
      throw ProtocolError(origin_ + ": window " + std::to_string(h.windowIndex) + " follows window " +
                          std::to_string(window_) + " (windows must arrive in order, none missing)");
    started_ = true;
    window_ = h.windowIndex;
    inWindow_ = true;
    ignoring_ = !share_.contains(window_);
    if (ignoring_) ++ignoredWindows_;
  } else if (!inWindow_ || h.windowIndex != window_ || h.sampleIndex != nextSample_) {
    throw ProtocolError(origin_ + ": got sample " + std::to_string(h.sampleIndex) + " of window " +
                        std::to_string(h.windowIndex) + ", expected sample " + std::to_string(nextSample_) +
                        " of window " + std::to_string(window_));
  }
  nextSample_ = h.sampleIndex + 1;
  if (!ignoring_) integrator_.addSample(static_cast<int>(h.sampleIndex), m.position, m.radius, m.velocity);
  if (nextSample_ == static_cast<std::uint32_t>(layout_.samples)) {
    inWindow_ = false;
    nextSample_ = 0;
    if (!ignoring_) integrator_.finishWindow(order_.line(window_), kspace_, stats_);
  }
}

void Acquisition::checkComplete() const {
  if (complete()) return;
  std::string need = std::to_string(share_.count) + " (mr.averages x map.nz)";
  if (p_.study.members > 1)
    need = std::to_string(share_.count) + ": windows " + std::to_string(share_.first) + " to " +
           std::to_string(share_.end() - 1) + " of the " + std::to_string(p_.scheduledExcitations()) +
           " (mr.averages x map.nz) are member " + std::to_string(p_.study.member) +
           "'s of study.members = " + std::to_string(p_.study.members);
  throw InputError(origin_ + ": the stream ended after " + std::to_string(done()) +
                   " complete excitations; the scene needs " + need);
}

}  // namespace fbmr::mr
