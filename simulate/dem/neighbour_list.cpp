#include "simulate/dem/neighbour_list.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"

namespace fbmr::dem {

bool NeighbourList::needsRebuild(const ParticleState& s) const {
  if (refX_.size() != s.size()) return true;
  const double limit2 = rebuildDisplacement2_m2();
  const std::size_t n = s.size();
  const auto& p = s.position;
  int rebuild = 0;
#pragma omp parallel for if (n >= c_minParallelParticles) reduction(| : rebuild) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = p.x[i] - refX_[i], dy = p.y[i] - refY_[i], dz = p.z[i] - refZ_[i];
    rebuild |= (dx * dx + dy * dy + dz * dz > limit2) ? 1 : 0;
  }
  return rebuild != 0;
}

std::int64_t NeighbourList::findPair(std::uint32_t i, std::uint32_t j) const noexcept {
  if (i + 1 >= offset_.size()) return -1;
  const auto first = partner_.begin() + offset_[i], last = partner_.begin() + offset_[i + 1];
  const auto it = std::lower_bound(first, last, j);
  return (it != last && *it == j) ? it - partner_.begin() : -1;
}

std::vector<NeighbourList::SavedPair> NeighbourList::activeSprings() const {
  std::vector<SavedPair> out;
  for (std::uint32_t i = 0; i + 1 < offset_.size(); ++i)
    for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k)
      if (spring.x[k] != 0.0 || spring.y[k] != 0.0 || spring.z[k] != 0.0)
        out.push_back({i, partner_[k], spring.x[k], spring.y[k], spring.z[k]});
  return out;
}

void NeighbourList::restoreSprings(const std::vector<SavedPair>& saved) {
  for (const auto& p : saved) {
    const std::int64_t k = findPair(p.i, p.j);
    if (k < 0)
      throw IoError("checkpoint: contact (" + std::to_string(p.i) + ", " + std::to_string(p.j) +
                    ") has a tangential spring but the particles are not neighbours");
    spring.x[k] = p.sx;
    spring.y[k] = p.sy;
    spring.z[k] = p.sz;
  }
}

CellBinning binIntoCells(const ParticleState& s, double skin_m) {
  const std::size_t n = s.size();
  const auto& p = s.position;
  CellBinning b;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, rMax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
    rMax = std::max(rMax, s.radius[i]);
  }
  const double cell = 2.0 * rMax + skin_m;
  int* dims = b.dims;
  for (int a = 0; a < 3; ++a) dims[a] = std::max(1, static_cast<int>((hi[a] - lo[a]) / cell) + 1);
  auto cellCoord = [&](double v, int a) { return std::min(dims[a] - 1, static_cast<int>((v - lo[a]) / cell)); };
  b.cellOf.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    b.cellOf[i] = static_cast<std::uint32_t>(
        (static_cast<std::size_t>(cellCoord(p.z[i], 2)) * dims[1] + cellCoord(p.y[i], 1)) * dims[0] +
        cellCoord(p.x[i], 0));
  return b;
}

void NeighbourList::sortIntoCells(const CellBinning& b) {
  const std::size_t n = b.cellOf.size();
  const std::size_t cells = static_cast<std::size_t>(b.dims[0]) * b.dims[1] * b.dims[2];
  cellStart_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cellStart_[b.cellOf[i] + 1];
  for (std::size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  cellParticles_.resize(n);
  std::vector<std::uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cellParticles_[fill[b.cellOf[i]]++] = static_cast<std::uint32_t>(i);
}

namespace {
// v resized to n entries; when it must grow, with room for a quarter more, so that a list that
// grows during a run reallocates (and faults in fresh pages, one thread) rarely, not every build.
template <class T>
void resizeWithRoom(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 4);
  v.resize(n);
}
}  // namespace

// Moves the next arrays in (nextOffset_, nextPartner_ filled), carrying the tangential springs
// over by (i, j); pairs that are new start unloaded. (Every entry is written here, in parallel.)
void NeighbourList::carrySprings(std::size_t n) {
  std::vector<std::uint32_t>& newOffset = nextOffset_;
  std::vector<std::uint32_t>& newPartner = nextPartner_;
  Vec3Array& newSpring = nextSpring_;
  for (std::vector<double>* a : {&newSpring.x, &newSpring.y, &newSpring.z}) resizeWithRoom(*a, newPartner.size());
  resizeWithRoom(row_, newPartner.size());
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = newOffset[i]; k < newOffset[i + 1]; ++k) {
      const std::int64_t old = findPair(static_cast<std::uint32_t>(i), newPartner[k]);
      newSpring.x[k] = old < 0 ? 0.0 : spring.x[old];
      newSpring.y[k] = old < 0 ? 0.0 : spring.y[old];
      newSpring.z[k] = old < 0 ? 0.0 : spring.z[old];
      row_[k] = static_cast<std::uint32_t>(i);
    }
  offset_.swap(newOffset);
  partner_.swap(newPartner);
  spring.swap(newSpring);
  if (builds_ == 0) {
    // The first build (the system's construction) also sizes the other buffers, which the second
    // build fills: their pages are faulted in here, not in a step.
    resizeWithRoom(nextOffset_, offset_.size());
    resizeWithRoom(nextPartner_, partner_.size());
    for (std::vector<double>* a : {&nextSpring_.x, &nextSpring_.y, &nextSpring_.z}) resizeWithRoom(*a, partner_.size());
  }
}

void NeighbourList::build(const ParticleState& s) {
  const std::size_t n = s.size();
  const auto& p = s.position;
  if (n >= std::numeric_limits<std::uint32_t>::max()) throw InputError("too many particles for 32-bit indices");

  const CellBinning binning = binIntoCells(s, skin_m_);
  sortIntoCells(binning);
  const std::vector<std::uint32_t>& cellOf = binning.cellOf;
  const int* dims = binning.dims;

  // Candidates j > i in the 27 surrounding cells: the three cells along x of each (y, z) row
  // are consecutive in cellParticles_, so nine ranges. One pass, in fixed chunks of particles
  // (each its own buffer, rows sorted by j), then the chunks are concatenated in order.
  auto visit = [&](std::size_t i, std::vector<std::uint32_t>& out) {
    const std::uint32_t c = cellOf[i];
    const int cx = static_cast<int>(c % dims[0]), cy = static_cast<int>((c / dims[0]) % dims[1]),
              cz = static_cast<int>(c / (static_cast<std::size_t>(dims[0]) * dims[1]));
    const int x0 = std::max(0, cx - 1), x1 = std::min(dims[0] - 1, cx + 1);
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = s.radius[i];
    const std::size_t first = out.size();
    for (int z = std::max(0, cz - 1); z <= std::min(dims[2] - 1, cz + 1); ++z)
      for (int y = std::max(0, cy - 1); y <= std::min(dims[1] - 1, cy + 1); ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * dims[1] + y) * dims[0];
        for (std::uint32_t k = cellStart_[row + x0]; k < cellStart_[row + x1 + 1]; ++k) {
          const std::uint32_t j = cellParticles_[k];
          if (j <= i) continue;
          const double rx = p.x[j] - xi, ry = p.y[j] - yi, rz = p.z[j] - zi;
          const double range = ri + s.radius[j] + skin_m_;  // in this order: its rounding decides edge pairs
          if (rx * rx + ry * ry + rz * rz < range * range) out.push_back(j);
        }
      }
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  };
  constexpr std::size_t chunk = 512;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  chunkPartners_.resize(chunks);
  std::vector<std::uint32_t>& newOffset = nextOffset_;
  newOffset.assign(n + 1, 0);
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(dynamic, 4)
  for (std::size_t b = 0; b < chunks; ++b) {
    std::vector<std::uint32_t>& out = chunkPartners_[b];
    out.clear();
    for (std::size_t i = b * chunk; i < std::min(n, (b + 1) * chunk); ++i) {
      const std::size_t before = out.size();
      visit(i, out);
      newOffset[i + 1] = static_cast<std::uint32_t>(out.size() - before);
    }
  }
  for (std::size_t i = 0; i < n; ++i) newOffset[i + 1] += newOffset[i];
  std::vector<std::uint32_t>& newPartner = nextPartner_;
  resizeWithRoom(newPartner, newOffset[n]);
#pragma omp parallel for if (n >= c_minParallelParticles) schedule(static)
  for (std::size_t b = 0; b < chunks; ++b)
    std::copy(chunkPartners_[b].begin(), chunkPartners_[b].end(), newPartner.begin() + newOffset[b * chunk]);

  carrySprings(n);

  refX_ = p.x;
  refY_ = p.y;
  refZ_ = p.z;
  ++builds_;
}

}  // namespace fbmr::dem
