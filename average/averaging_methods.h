// The five time-averaging methods of the paper (section 3.1-3.2, eq 1-6), as accumulators over
// frames. Memory is a few arrays of grid size, independent of the number of frames.
//
//  frame1                    eq 1-3: per frame, the top-hat-weighted mean velocity of each voxel;
//                            averaged over the frames in which the voxel holds a particle.
//  frame2                    as frame1, but a frame with an empty voxel counts as zero velocity:
//                            the sum is divided by all frames. (A voxel never occupied is NaN.)
//  particle_tophat           eq 4 with eq 3: sum over frames and particles of w v / sum of w.
//  particle_gaussian         eq 4 with eq 5.
//  particle_volume_gaussian  eq 4 with eq 6.
// A particle belongs to the voxel that holds its centre (section 3.1); voxels are the pixels of
// the shared MapGrid in x-z; y is the slice direction.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/map_file.h"
#include "common/map_grid.h"
#include "common/slice_config.h"

namespace fbmr {

enum class AveragingMethod { frame1, frame2, particleTophat, particleGaussian, particleVolumeGaussian };

// A method is a composition, the shape of MercuryDPM's coarse-graining: a slice kernel (the
// weight of a particle by its distance from the slice centre), a particle weight, and a
// normalisation. Adding a method is one enum value and one row of the registry.
enum class SliceKernel { tophat, gaussian };  // eq 3, eq 5
enum class ParticleWeight { one, volume };    // 1, or the sphere volume of eq 6
enum class Normalisation {
  particleSum,             // eq 4: sum over frames and particles of w v / sum of w
  voxelMeanOverOccupied,   // eq 2 per frame, then eq 1 over the frames in which the voxel held weight
  voxelMeanOverAllFrames,  // eq 2 per frame, then summed over all frames: an empty voxel adds 0
};

struct AveragingSpec {
  const char* name;
  AveragingMethod method;
  SliceKernel kernel;
  ParticleWeight weight;
  Normalisation normalisation;
  // What the stored weight and weighted sum mean, with their units (docs/formats.md, map files).
  const char* weightMeaning;
  const char* weightUnits;
  const char* weightedSumMeaning;
  const char* weightedSumUnits;
};

// The registry of methods (one visible list, docs/style.md practice 4), in enum order.
const std::vector<AveragingSpec>& averagingMethodRegistry();
const AveragingSpec& specOf(AveragingMethod m);
// Parses "frame1,particle_gaussian" (InputError naming an unknown method and listing the known).
std::vector<AveragingMethod> parseAveragingMethods(const std::string& list);
std::string methodName(AveragingMethod m);

// One frame as the averager needs it (N particles).
struct FrameData {
  std::span<const double> position;  // N x 3, m
  std::span<const double> velocity;  // N x 3, m/s
  std::span<const double> radius;    // N, m
};

// The sums behind one method's map, over all frames: velocity = weightedSum / denominator per
// voxel, the denominator being `weight` for frame1 and the particle methods (eq 1 over occupied
// frames, eq 4) and the frame count for frame2. Being sums over frames, the sums of two sets of
// frames add to the sums of their union (average --merge), which their maps do not.
//   frame1, frame2: weightedSum = sum over frames of the voxel's eq 2 mean (m/s frames),
//                   weight = frames in which the voxel held a particle of the slice;
//   particle_*:     weightedSum = sum of w v_z, weight = sum of w (eq 3, 5, 6).
struct MethodSums {
  AveragingMethod method;
  std::vector<double> weightedSum, weight;  // nz * nx, [n][m]
};
struct AverageSums {
  std::vector<MethodSums> methods;
  std::uint64_t frames = 0;
  std::uint64_t outsideGrid = 0;  // particle-frames whose centre lay outside the map grid
};

// Adds part's sums to total's (the same methods, in the same order, on the same grid).
void addSums(AverageSums& total, const AverageSums& part);

// The maps of the sums (NaN where the denominator is 0), with their parameters.
std::vector<VelocityMap> mapsFromSums(const MapGrid& grid, const SliceConfig& slice, const AverageSums& sums);

class Averager {
 public:
  Averager(const MapGrid& grid, const SliceConfig& slice, std::vector<AveragingMethod> methods);
  // Adds one frame. Deterministic: the result does not depend on the OpenMP thread count.
  void addFrame(const FrameData& frame);
  std::uint64_t frames() const noexcept { return frames_; }
  // Particle-frames whose centre lay outside the map grid (counted, not silently dropped).
  std::uint64_t outsideGrid() const noexcept;
  AverageSums sums() const;
  std::vector<VelocityMap> maps() const { return mapsFromSums(grid_, slice_, sums()); }

 private:
  friend struct AveragerStateAccess;  // checkpoints (averager_state.cpp)
  // Particles are split into fixed blocks of c_blockParticles (independent of the thread count);
  // each block keeps its own sums, over its particles and all frames, and the blocks are added in
  // block order when a frame's voxel means or the final maps are formed. So the result is the
  // same for any number of threads, and no per-particle scratch is needed.
  static constexpr std::size_t c_blockParticles = 8192;
  // A channel accumulates sum w v and sum w of one (kernel, particle weight): over all frames
  // for a particle-sum method, over one frame for voxel means (shared by the voxel-mean methods
  // of the same kernel and weight, e.g. frame1 and frame2). A voxel-mean channel also keeps its
  // sums over frames: the sum of the voxel means (m/s frames) and the frames in which the voxel
  // held weight (both empty for a particle-sum channel).
  struct Channel {
    SliceKernel kernel;
    ParticleWeight weight;
    bool perFrame;
    std::vector<double> meanSum, occupied;
  };
  struct ChannelSums {
    std::vector<double> wv, w;
  };
  struct BlockSums {
    std::vector<ChannelSums> channels;  // as channels_
    std::uint64_t outside = 0;
  };
  std::size_t channelOf(SliceKernel kernel, ParticleWeight weight, bool perFrame);
  void accumulateBlock(const FrameData& frame, std::size_t first, std::size_t last, BlockSums& sums) const;
  std::vector<double> summed(std::size_t channel, std::vector<double> ChannelSums::*field) const;

  MapGrid grid_;
  SliceConfig slice_;
  std::vector<AveragingMethod> methods_;
  std::vector<Channel> channels_;
  bool usesKernel_[2] = {false, false};     // by SliceKernel: does some channel weigh by it
  std::vector<std::size_t> methodChannel_;  // per method, its channel
  std::uint64_t frames_ = 0;
  std::vector<BlockSums> blocks_;
};

}  // namespace fbmr
