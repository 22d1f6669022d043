#include "average/averaging_methods.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "common/scene.h"
#include "common/slice_weights.h"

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
  for (auto* v : {&frameMeanSum_, &occupied_}) v->assign(grid.pixelCount(), 0.0);
}

// One block of particles of one frame: pixel, slice weights (eq 3, 5, 6), and the sums of eq 2
// (this frame, top-hat) and eq 4 (all frames).
void Averager::accumulateBlock(const FrameData& f, std::size_t first, std::size_t last, BlockSums& b) const {
  const bool needTophat = frameMethods_ || tophat_, needGauss = gaussian_ || volume_;
  if (frameMethods_) {
    std::fill(b.frameW.begin(), b.frameW.end(), 0.0);
    std::fill(b.frameWv.begin(), b.frameWv.end(), 0.0);
  }
  for (std::size_t i = first; i < last; ++i) {
    const std::int64_t p = grid_.pixelOf(f.position[3 * i], f.position[3 * i + 2]);
    if (p < 0) {
      ++b.outside;  // counted, never silently dropped
      continue;
    }
    const double v = f.velocity[3 * i + 2];
    const double y = f.position[3 * i + 1] - slice_.centreY_m;
    const double wt = needTophat ? tophatWeight(y, slice_.tophatHalfwidth_m) : 0.0;
    if (frameMethods_ && wt != 0.0) {
      b.frameW[p] += wt;
      b.frameWv[p] += wt * v;
    }
    if (tophat_) {
      b.tophatW[p] += wt;
      b.tophatWv[p] += wt * v;
    }
    if (!needGauss) continue;
    const double wg = gaussianWeight(y, slice_.gaussianSigma_m);
    if (gaussian_) {
      b.gaussW[p] += wg;
      b.gaussWv[p] += wg * v;
    }
    if (volume_) {
      const double wv = wg * sphereVolume(f.radius[i]);  // eq 6
      b.volW[p] += wv;
      b.volWv[p] += wv * v;
    }
  }
}

void Averager::addFrame(const FrameData& f) {
  const std::size_t n = f.radius.size();
  const std::size_t nBlocks = (n + c_blockParticles - 1) / c_blockParticles;
  const std::size_t pixels = grid_.pixelCount();
  while (blocks_.size() < nBlocks) {
    BlockSums b;
    for (auto* v : {&b.frameW, &b.frameWv, &b.tophatWv, &b.tophatW, &b.gaussWv, &b.gaussW, &b.volWv, &b.volW})
      v->assign(pixels, 0.0);
    blocks_.push_back(std::move(b));
  }
#pragma omp parallel for schedule(static, 1)
  for (std::size_t k = 0; k < nBlocks; ++k)
    accumulateBlock(f, k * c_blockParticles, std::min(n, (k + 1) * c_blockParticles), blocks_[k]);

  // Eq 2 per voxel from the blocks in order, then eq 1: frame1 over occupied frames, frame2 over
  // all frames (an empty voxel adds zero).
  if (frameMethods_) {
    for (std::size_t p = 0; p < pixels; ++p) {
      double w = 0.0, wv = 0.0;
      for (std::size_t k = 0; k < nBlocks; ++k) {
        w += blocks_[k].frameW[p];
        wv += blocks_[k].frameWv[p];
      }
      if (w == 0.0) continue;
      frameMeanSum_[p] += wv / w;
      occupied_[p] += 1.0;
    }
  }
  ++frames_;
}

std::uint64_t Averager::outsideGrid() const noexcept {
  std::uint64_t total = 0;
  for (const auto& b : blocks_) total += b.outside;
  return total;
}

std::vector<double> Averager::summed(std::vector<double> BlockSums::*field) const {
  std::vector<double> total(grid_.pixelCount(), 0.0);
  for (const auto& b : blocks_)
    for (std::size_t p = 0; p < total.size(); ++p) total[p] += (b.*field)[p];
  return total;
}

AverageSums Averager::sums() const {
  AverageSums out;
  out.frames = frames_;
  out.outsideGrid = outsideGrid();
  for (AveragingMethod m : methods_) {
    switch (m) {
      case AveragingMethod::frame1:
      case AveragingMethod::frame2: out.methods.push_back({m, frameMeanSum_, occupied_}); break;
      case AveragingMethod::particleTophat:
        out.methods.push_back({m, summed(&BlockSums::tophatWv), summed(&BlockSums::tophatW)});
        break;
      case AveragingMethod::particleGaussian:
        out.methods.push_back({m, summed(&BlockSums::gaussWv), summed(&BlockSums::gaussW)});
        break;
      case AveragingMethod::particleVolumeGaussian:
        out.methods.push_back({m, summed(&BlockSums::volWv), summed(&BlockSums::volW)});
        break;
    }
  }
  return out;
}

void addSums(AverageSums& total, const AverageSums& part) {
  if (total.methods.size() != part.methods.size()) throw std::logic_error("addSums: different methods");
  total.frames += part.frames;
  total.outsideGrid += part.outsideGrid;
  for (std::size_t m = 0; m < total.methods.size(); ++m) {
    MethodSums& t = total.methods[m];
    const MethodSums& p = part.methods[m];
    for (std::size_t i = 0; i < t.weight.size(); ++i) {
      t.weightedSum[i] += p.weightedSum[i];
      t.weight[i] += p.weight[i];
    }
  }
}

namespace {

// Meaning and units of a method's weight and weighted sum, and its slice parameter.
void describeSums(AveragingMethod m, const SliceConfig& slice, VelocityMap& map) {
  switch (m) {
    case AveragingMethod::frame1:
    case AveragingMethod::frame2:
      map.parameters["tophat_halfwidth_m"] = slice.tophatHalfwidth_m;
      map.weightMeaning = "frames in which the voxel held a particle of the top-hat slice";
      map.weightUnits = "frames";
      map.weightedSumMeaning = "sum over frames of the voxel's top-hat-weighted mean velocity (eq 2)";
      map.weightedSumUnits = "m/s frames";
      return;
    case AveragingMethod::particleTophat:
      map.parameters["tophat_halfwidth_m"] = slice.tophatHalfwidth_m;
      map.weightMeaning = "particle-frames in the top-hat slice (sum of eq 3 weights)";
      map.weightUnits = c_dimensionless;
      map.weightedSumMeaning = "sum of eq 3 weight times v_z over particle-frames";
      map.weightedSumUnits = "m/s";
      return;
    case AveragingMethod::particleGaussian:
      map.parameters["gaussian_sigma_m"] = slice.gaussianSigma_m;
      map.weightMeaning = "sum of Gaussian slice weights (eq 5) over particle-frames";
      map.weightUnits = c_dimensionless;
      map.weightedSumMeaning = "sum of eq 5 weight times v_z over particle-frames";
      map.weightedSumUnits = "m/s";
      return;
    case AveragingMethod::particleVolumeGaussian:
      map.parameters["gaussian_sigma_m"] = slice.gaussianSigma_m;
      map.weightMeaning = "sum of volume-weighted Gaussian slice weights (eq 6) over particle-frames";
      map.weightUnits = "m^3";
      map.weightedSumMeaning = "sum of eq 6 weight times v_z over particle-frames";
      map.weightedSumUnits = "m^4/s";
      return;
  }
}

}  // namespace

std::vector<VelocityMap> mapsFromSums(const MapGrid& grid, const SliceConfig& slice, const AverageSums& sums) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t p = grid.pixelCount();
  std::vector<VelocityMap> out;
  for (const MethodSums& m : sums.methods) {
    VelocityMap map;
    map.method = methodName(m.method);
    map.grid = grid;
    map.parameters["frames"] = static_cast<double>(sums.frames);
    map.parameters["slice_centre_y_m"] = slice.centreY_m;
    describeSums(m.method, slice, map);
    map.weight = m.weight;
    map.weightedSum = m.weightedSum;
    map.velocity_m_s.assign(p, nan);
    const bool perFrame = m.method == AveragingMethod::frame2;  // an empty voxel's frame counts as 0
    for (std::size_t i = 0; i < p; ++i)
      if (m.weight[i] > 0.0)
        map.velocity_m_s[i] = m.weightedSum[i] / (perFrame ? static_cast<double>(sums.frames) : m.weight[i]);
    out.push_back(std::move(map));
  }
  return out;
}

}  // namespace fbmr
