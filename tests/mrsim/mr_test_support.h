// Helpers for the mrsim unit tests: a scene from a few overrides, and synthetic windows of
// particle motion fed through the same path as the stream (SnapshotView -> Acquisition).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/message.h"
#include "common/scene.h"
#include "mrsim/acquisition.h"
#include "mrsim/sequence.h"

namespace fbmr::mr::test {

inline Scene scene(const std::vector<std::string>& overrides = {}) {
  return Scene::fromString("[mr]\naverages = 1\n", "test.toml", overrides);
}

// Position and velocity of particle i at time t (s) from the excitation.
struct Motion3 {
  double x, y, z, vx, vy, vz;
};
using MotionFn = std::function<Motion3(std::size_t i, double t)>;

// Feeds window w of n particles (radius r) through the acquisition, one message per sample.
inline void feedWindow(Acquisition& acq, const SequenceParams& p, std::uint32_t w, std::size_t n,
                       const MotionFn& motion, double radius_m = 0.6e-3) {
  const int samples = p.samplesPerWindow();
  std::vector<double> pos(3 * n), vel(3 * n), rad(n, radius_m);
  for (int s = 0; s < samples; ++s) {
    const double t = s * p.sampleInterval_s;
    for (std::size_t i = 0; i < n; ++i) {
      const Motion3 m = motion(i, t);
      pos[3 * i] = m.x, pos[3 * i + 1] = m.y, pos[3 * i + 2] = m.z;
      vel[3 * i] = m.vx, vel[3 * i + 1] = m.vy, vel[3 * i + 2] = m.vz;
    }
    SnapshotView v{};
    v.header.topic = static_cast<std::uint16_t>(Topic::mr);
    v.header.particleCount = n;
    v.header.windowIndex = w;
    v.header.sampleIndex = static_cast<std::uint32_t>(s);
    v.header.samplesPerWindow = static_cast<std::uint32_t>(samples);
    v.header.sampleInterval_s = p.sampleInterval_s;
    v.header.windowStart_s = w * p.excitationInterval_s;
    v.header.time_s = v.header.windowStart_s + t;
    v.position = pos;
    if (s == 0) {
      v.velocity = vel;
      v.radius = rad;
    }
    acq.add(v);
  }
}

// Runs every excitation of the study's schedule (a member acquires its block of them).
inline void feedAll(Acquisition& acq, const SequenceParams& p, std::size_t n, const MotionFn& motion) {
  for (std::uint32_t w = 0; w < p.scheduledExcitations(); ++w) feedWindow(acq, p, w, n, motion);
}

}  // namespace fbmr::mr::test
