#include "average/averaging_methods.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "common/scene.h"
#include "common/slice_weights.h"

namespace fbmr {

const std::vector<AveragingSpec>& averagingMethodRegistry() {
  using K = SliceKernel;
  using W = ParticleWeight;
  using N = Normalisation;
  static const std::vector<AveragingSpec> registry = {
      {"frame1", AveragingMethod::frame1, K::tophat, W::one, N::voxelMeanOverOccupied,
       "frames in which the voxel held a particle of the top-hat slice", "frames",
       "sum over frames of the voxel's top-hat-weighted mean velocity (eq 2)", "m/s frames"},
      {"frame2", AveragingMethod::frame2, K::tophat, W::one, N::voxelMeanOverAllFrames,
       "frames in which the voxel held a particle of the top-hat slice", "frames",
       "sum over frames of the voxel's top-hat-weighted mean velocity (eq 2)", "m/s frames"},
      {"particle_tophat", AveragingMethod::particleTophat, K::tophat, W::one, N::particleSum,
       "particle-frames in the top-hat slice (sum of eq 3 weights)", "1",
       "sum of eq 3 weight times v_z over particle-frames", "m/s"},
      {"particle_gaussian", AveragingMethod::particleGaussian, K::gaussian, W::one, N::particleSum,
       "sum of Gaussian slice weights (eq 5) over particle-frames", "1",
       "sum of eq 5 weight times v_z over particle-frames", "m/s"},
      {"particle_volume_gaussian", AveragingMethod::particleVolumeGaussian, K::gaussian, W::volume, N::particleSum,
       "sum of volume-weighted Gaussian slice weights (eq 6) over particle-frames", "m^3",
       "sum of eq 6 weight times v_z over particle-frames", "m^4/s"},
  };
  return registry;
}

const AveragingSpec& specOf(AveragingMethod m) {
  for (const auto& spec : averagingMethodRegistry())
    if (spec.method == m) return spec;
  throw std::logic_error("averaging method without a registry row");
}

std::string methodName(AveragingMethod m) { return specOf(m).name; }

std::vector<AveragingMethod> parseAveragingMethods(const std::string& list) {
  std::vector<AveragingMethod> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, comma - start);
    start = comma + 1;
    if (name.empty()) continue;
    const auto& reg = averagingMethodRegistry();
    auto it = std::find_if(reg.begin(), reg.end(), [&](const auto& e) { return e.name == name; });
    if (it == reg.end()) {
      std::string known;
      for (const auto& e : reg) {
        if (!known.empty()) known += ", ";
        known += e.name;
      }
      throw InputError("--methods: unknown method '" + name + "' (known: " + known + ")");
    }
    if (std::find(out.begin(), out.end(), it->method) == out.end()) out.push_back(it->method);
  }
  if (out.empty()) throw InputError("--methods: no method given");
  return out;
}

Averager::Averager(const MapGrid& grid, const SliceConfig& slice, std::vector<AveragingMethod> methods)
    : grid_(grid), slice_(slice), methods_(std::move(methods)) {
  for (AveragingMethod m : methods_) {
    const AveragingSpec& spec = specOf(m);
    methodChannel_.push_back(channelOf(spec.kernel, spec.weight, spec.normalisation != Normalisation::particleSum));
  }
}

std::size_t Averager::channelOf(SliceKernel kernel, ParticleWeight weight, bool perFrame) {
  for (std::size_t c = 0; c < channels_.size(); ++c)
    if (perFrame && channels_[c].perFrame && channels_[c].kernel == kernel && channels_[c].weight == weight) return c;
  Channel channel{kernel, weight, perFrame, {}, {}};
  if (perFrame)
    for (auto* v : {&channel.meanSum, &channel.occupied}) v->assign(grid_.pixelCount(), 0.0);
  channels_.push_back(std::move(channel));
  usesKernel_[static_cast<int>(kernel)] = true;
  return channels_.size() - 1;
}

namespace {

double kernelWeight(SliceKernel kernel, double y_m, const SliceConfig& slice) {
  return kernel == SliceKernel::tophat ? tophatWeight(y_m, slice.tophatHalfwidth_m)   // eq 3
                                       : gaussianWeight(y_m, slice.gaussianSigma_m);  // eq 5
}

}  // namespace

// One block of particles of one frame: pixel, then per channel the weight (kernel x particle
// weight, eq 3, 5, 6) and the sums w v_z and w of eq 2 (this frame) or eq 4 (all frames).
void Averager::accumulateBlock(const FrameData& f, std::size_t first, std::size_t last, BlockSums& b) const {
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    if (!channels_[c].perFrame) continue;
    std::fill(b.channels[c].w.begin(), b.channels[c].w.end(), 0.0);
    std::fill(b.channels[c].wv.begin(), b.channels[c].wv.end(), 0.0);
  }
  for (std::size_t i = first; i < last; ++i) {
    const std::int64_t p = grid_.pixelOf(f.position[3 * i], f.position[3 * i + 2]);
    if (p < 0) {
      ++b.outside;  // counted, never silently dropped
      continue;
    }
    const double v = f.velocity[3 * i + 2];
    const double y = f.position[3 * i + 1] - slice_.centreY_m;
    // Each kernel once per particle, however many channels weigh by it.
    double kernelW[2] = {0.0, 0.0};
    for (SliceKernel k : {SliceKernel::tophat, SliceKernel::gaussian})
      if (usesKernel_[static_cast<int>(k)]) kernelW[static_cast<int>(k)] = kernelWeight(k, y, slice_);
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      const Channel& ch = channels_[c];
      double w = kernelW[static_cast<int>(ch.kernel)];
      if (ch.weight == ParticleWeight::volume) w *= sphereVolume(f.radius[i]);  // eq 6
      if (ch.perFrame && w == 0.0) continue;
      b.channels[c].w[p] += w;
      b.channels[c].wv[p] += w * v;
    }
  }
}

void Averager::addFrame(const FrameData& f) {
  const std::size_t n = f.radius.size();
  const std::size_t nBlocks = (n + c_blockParticles - 1) / c_blockParticles;
  const std::size_t pixels = grid_.pixelCount();
  while (blocks_.size() < nBlocks) {
    BlockSums b;
    b.channels.resize(channels_.size());
    for (auto& ch : b.channels)
      for (auto* v : {&ch.wv, &ch.w}) v->assign(pixels, 0.0);
    blocks_.push_back(std::move(b));
  }
#pragma omp parallel for schedule(static, 1)
  for (std::size_t k = 0; k < nBlocks; ++k)
    accumulateBlock(f, k * c_blockParticles, std::min(n, (k + 1) * c_blockParticles), blocks_[k]);

  // Eq 2 per voxel from the blocks in order, then the sums of eq 1 over the frames.
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    if (!channels_[c].perFrame) continue;
    Channel& means = channels_[c];
    for (std::size_t p = 0; p < pixels; ++p) {
      double w = 0.0, wv = 0.0;
      for (std::size_t k = 0; k < nBlocks; ++k) {
        w += blocks_[k].channels[c].w[p];
        wv += blocks_[k].channels[c].wv[p];
      }
      if (w == 0.0) continue;
      means.meanSum[p] += wv / w;
      means.occupied[p] += 1.0;
    }
  }
  ++frames_;
}

std::uint64_t Averager::outsideGrid() const noexcept {
  std::uint64_t total = 0;
  for (const auto& b : blocks_) total += b.outside;
  return total;
}

std::vector<double> Averager::summed(std::size_t channel, std::vector<double> ChannelSums::*field) const {
  std::vector<double> total(grid_.pixelCount(), 0.0);
  for (const auto& b : blocks_)
    for (std::size_t p = 0; p < total.size(); ++p) total[p] += (b.channels[channel].*field)[p];
  return total;
}

AverageSums Averager::sums() const {
  AverageSums out;
  out.frames = frames_;
  out.outsideGrid = outsideGrid();
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    const std::size_t c = methodChannel_[k];
    if (channels_[c].perFrame)
      out.methods.push_back({methods_[k], channels_[c].meanSum, channels_[c].occupied});
    else
      out.methods.push_back({methods_[k], summed(c, &ChannelSums::wv), summed(c, &ChannelSums::w)});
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
void describeSums(const AveragingSpec& spec, const SliceConfig& slice, VelocityMap& map) {
  if (spec.kernel == SliceKernel::tophat)
    map.parameters["tophat_halfwidth_m"] = slice.tophatHalfwidth_m;
  else
    map.parameters["gaussian_sigma_m"] = slice.gaussianSigma_m;
  map.weightMeaning = spec.weightMeaning;
  map.weightUnits = spec.weightUnits;
  map.weightedSumMeaning = spec.weightedSumMeaning;
  map.weightedSumUnits = spec.weightedSumUnits;
}

}  // namespace

std::vector<VelocityMap> mapsFromSums(const MapGrid& grid, const SliceConfig& slice, const AverageSums& sums) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t p = grid.pixelCount();
  std::vector<VelocityMap> out;
  for (const MethodSums& m : sums.methods) {
    VelocityMap map;
    const AveragingSpec& spec = specOf(m.method);
    map.method = spec.name;
    map.grid = grid;
    map.parameters["frames"] = static_cast<double>(sums.frames);
    map.parameters["slice_centre_y_m"] = slice.centreY_m;
    describeSums(spec, slice, map);
    map.weight = m.weight;
    map.weightedSum = m.weightedSum;
    map.velocity_m_s.assign(p, nan);
    // voxelMeanOverAllFrames: an empty voxel's frame counts as 0, so the sum is divided by all frames.
    const bool perFrame = spec.normalisation == Normalisation::voxelMeanOverAllFrames;
    for (std::size_t i = 0; i < p; ++i)
      if (m.weight[i] > 0.0)
        map.velocity_m_s[i] = m.weightedSum[i] / (perFrame ? static_cast<double>(sums.frames) : m.weight[i]);
    out.push_back(std::move(map));
  }
  return out;
}

}  // namespace fbmr
