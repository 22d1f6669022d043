#include "average/averaging_methods.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "average/slice_weights.h"
#include "common/errors.h"
#include "common/scene.h"

namespace fbmr {

namespace {
// UDUNITS spelling of "dimensionless" (a named constant also sidesteps GCC 12 bug 105329).
const std::string c_dimensionless = "1";
}  // namespace

const std::vector<std::pair<std::string, AveragingMethod>>& averagingMethodRegistry() {
  static const std::vector<std::pair<std::string, AveragingMethod>> registry = {
      {"frame1", AveragingMethod::frame1},
      {"frame2", AveragingMethod::frame2},
      {"particle_tophat", AveragingMethod::particleTophat},
      {"particle_gaussian", AveragingMethod::particleGaussian},
      {"particle_volume_gaussian", AveragingMethod::particleVolumeGaussian},
  };
  return registry;
}

std::string methodName(AveragingMethod m) {
  for (const auto& [name, method] : averagingMethodRegistry())
    if (method == m) return name;
  return "?";
}

std::vector<AveragingMethod> parseAveragingMethods(const std::string& list) {
  std::vector<AveragingMethod> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, comma - start);
    start = comma + 1;
    if (name.empty()) continue;
    const auto& reg = averagingMethodRegistry();
    auto it = std::find_if(reg.begin(), reg.end(), [&](const auto& e) { return e.first == name; });
    if (it == reg.end()) {
      std::string known;
      for (const auto& e : reg) {
        if (!known.empty()) known += ", ";
        known += e.first;
      }
      throw InputError("--methods: unknown method '" + name + "' (known: " + known + ")");
    }
    if (std::find(out.begin(), out.end(), it->second) == out.end()) out.push_back(it->second);
  }
  if (out.empty()) throw InputError("--methods: no method given");
  return out;
}

SliceConfig SliceConfig::fromScene(const Scene& scene) {
  return {scene.getDouble("average.tophat_halfwidth_m"), scene.getDouble("average.gaussian_sigma_m"),
          scene.getDouble("average.slice_centre_y_m")};
}

Averager::Averager(const MapGrid& grid, const SliceConfig& slice, std::vector<AveragingMethod> methods)
    : grid_(grid), slice_(slice), methods_(std::move(methods)) {
  auto has = [&](AveragingMethod m) { return std::find(methods_.begin(), methods_.end(), m) != methods_.end(); };
  frameMethods_ = has(AveragingMethod::frame1) || has(AveragingMethod::frame2);
  tophat_ = has(AveragingMethod::particleTophat);
  gaussian_ = has(AveragingMethod::particleGaussian);
  volume_ = has(AveragingMethod::particleVolumeGaussian);
  const std::size_t p = grid.pixelCount();
  for (auto* v : {&frameW_, &frameWv_, &f1Sum_, &f2Sum_, &occupied_, &tophatWv_, &tophatW_, &gaussWv_, &gaussW_,
                  &volWv_, &volW_})
    v->assign(p, 0.0);
}

// Per-particle work, in parallel: pixel, axial velocity and the slice weights each method needs.
void Averager::prepare(const FrameData& f) {
  const std::size_t n = f.radius.size();
  pixel_.resize(n);
  vz_.resize(n);
  wTophat_.resize(n);
  wGaussian_.resize(n);
  wVolume_.resize(n);
  const bool needTophat = frameMethods_ || tophat_, needGauss = gaussian_ || volume_;
  const MapGrid grid = grid_;
  const SliceConfig s = slice_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    pixel_[i] = static_cast<std::int32_t>(grid.pixelOf(f.position[3 * i], f.position[3 * i + 2]));
    vz_[i] = f.velocity[3 * i + 2];
    const double y = f.position[3 * i + 1] - s.centreY_m;
    wTophat_[i] = needTophat ? tophatWeight(y, s.tophatHalfwidth_m) : 0.0;
    const double g = needGauss ? gaussianWeight(y, s.gaussianSigma_m) : 0.0;
    wGaussian_[i] = g;
    wVolume_[i] = volume_ ? g * sphereVolume(f.radius[i]) : 0.0;  // eq 6
  }
}

// Eq 2 per frame, then eq 1 for frame1 (occupied frames only) and frame2 (all frames).
void Averager::accumulateFrameMethods(std::size_t n) {
  std::fill(frameW_.begin(), frameW_.end(), 0.0);
  std::fill(frameWv_.begin(), frameWv_.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t p = pixel_[i];
    if (p < 0 || wTophat_[i] == 0.0) continue;
    frameW_[p] += wTophat_[i];
    frameWv_[p] += wTophat_[i] * vz_[i];
  }
  for (std::size_t p = 0; p < frameW_.size(); ++p) {
    if (frameW_[p] == 0.0) continue;  // empty voxel: frame1 skips it, frame2 adds zero
    const double v = frameWv_[p] / frameW_[p];
    f1Sum_[p] += v;
    f2Sum_[p] += v;
    occupied_[p] += 1.0;
  }
}

// Eq 4 with the weights of eq 3, 5 and 6: sums over particles and frames.
void Averager::accumulateParticleMethods(std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t p = pixel_[i];
    if (p < 0) continue;
    const double v = vz_[i];
    if (tophat_) {
      tophatW_[p] += wTophat_[i];
      tophatWv_[p] += wTophat_[i] * v;
    }
    if (gaussian_) {
      gaussW_[p] += wGaussian_[i];
      gaussWv_[p] += wGaussian_[i] * v;
    }
    if (volume_) {
      volW_[p] += wVolume_[i];
      volWv_[p] += wVolume_[i] * v;
    }
  }
}

void Averager::addFrame(const FrameData& f) {
  const std::size_t n = f.radius.size();
  prepare(f);
  std::uint64_t outside = 0;
  for (std::size_t i = 0; i < n; ++i) outside += pixel_[i] < 0;
  outside_ += outside;
  // The sums run serially in particle order, so they do not depend on the thread count.
  if (frameMethods_) accumulateFrameMethods(n);
  if (tophat_ || gaussian_ || volume_) accumulateParticleMethods(n);
  ++frames_;
}

std::vector<VelocityMap> Averager::maps() const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t p = grid_.pixelCount();
  std::vector<VelocityMap> out;
  for (AveragingMethod m : methods_) {
    VelocityMap map;
    map.method = methodName(m);
    map.grid = grid_;
    map.velocity_m_s.assign(p, nan);
    map.weight.assign(p, 0.0);
    map.parameters["frames"] = static_cast<double>(frames_);
    map.parameters["slice_centre_y_m"] = slice_.centreY_m;
    auto ratio = [&](const std::vector<double>& num, const std::vector<double>& den) {
      for (std::size_t i = 0; i < p; ++i) {
        map.weight[i] = den[i];
        if (den[i] > 0.0) map.velocity_m_s[i] = num[i] / den[i];
      }
    };
    switch (m) {
      case AveragingMethod::frame1:
      case AveragingMethod::frame2:
        map.parameters["tophat_halfwidth_m"] = slice_.tophatHalfwidth_m;
        map.weightMeaning = "frames in which the voxel held a particle of the top-hat slice";
        map.weightUnits = "frames";
        for (std::size_t i = 0; i < p; ++i) {
          map.weight[i] = occupied_[i];
          if (occupied_[i] > 0.0)
            map.velocity_m_s[i] = m == AveragingMethod::frame1 ? f1Sum_[i] / occupied_[i]
                                                               : f2Sum_[i] / static_cast<double>(frames_);
        }
        break;
      case AveragingMethod::particleTophat:
        map.parameters["tophat_halfwidth_m"] = slice_.tophatHalfwidth_m;
        map.weightMeaning = "particle-frames in the top-hat slice (sum of eq 3 weights)";
        map.weightUnits = c_dimensionless;
        ratio(tophatWv_, tophatW_);
        break;
      case AveragingMethod::particleGaussian:
        map.parameters["gaussian_sigma_m"] = slice_.gaussianSigma_m;
        map.weightMeaning = "sum of Gaussian slice weights (eq 5) over particle-frames";
        map.weightUnits = c_dimensionless;
        ratio(gaussWv_, gaussW_);
        break;
      case AveragingMethod::particleVolumeGaussian:
        map.parameters["gaussian_sigma_m"] = slice_.gaussianSigma_m;
        map.weightMeaning = "sum of volume-weighted Gaussian slice weights (eq 6) over particle-frames";
        map.weightUnits = "m^3";
        ratio(volWv_, volW_);
        break;
    }
    out.push_back(std::move(map));
  }
  return out;
}

}  // namespace fbmr
