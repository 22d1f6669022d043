#include "simulate/fluid/voidage.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/constants.h"
#include "common/errors.h"
#include "common/scene.h"
#include "common/sphere_volume.h"
#include "simulate/fluid/voidage_grid.h"
#include "simulate/fluid/weight_spread.h"

namespace fbmr::fluid {
namespace {

// Fraction of a sphere of radius R whose coordinate relative to the centre is below s
// (docs/physics.md 7.4: one minus the cap fraction f(s)); exactly 0 / 1 beyond -R / +R.
// invRadius = 1 / R, formed once per sphere (a multiply here instead of a division).
double capBelow(double s, double invRadius) noexcept {
  const double u = s * invRadius;
  if (u <= -1.0) return 0.0;
  if (u >= 1.0) return 1.0;
  return 0.25 * (1.0 + u) * (1.0 + u) * (2.0 - u);
}

struct Factor {
  int index;
  double weight;
};

// Split of a sphere at `centre` (radius R) over the slabs [k w, (k+1) w), k = 0 .. n-1, the first
// and last slab extended to -inf / +inf (invWidth = 1 / w). Appends the non-zero factors to `out`.
void slabFactors(double centre, double radius, double invRadius, double width, double invWidth, int n,
                 std::vector<Factor>& out) {
  const auto clampSlab = [n](double x) { return x <= 0.0 ? 0 : std::min(static_cast<int>(x), n - 1); };
  // (A first or last slab one off by rounding only adds or drops a factor of 0.)
  const int first = clampSlab((centre - radius) * invWidth), last = clampSlab((centre + radius) * invWidth);
  for (int k = first; k <= last; ++k) {
    const double lo = k == 0 ? 0.0 : capBelow(k * width - centre, invRadius);
    const double hi = k == n - 1 ? 1.0 : capBelow((k + 1) * width - centre, invRadius);
    if (hi > lo) out.push_back({k, hi - lo});
  }
}

// atan2(y, x) / (2 pi) in [0, 1], to within 3e-4 of a turn (atan t = t (pi/4 + (1 - t) (0.2447 + 0.0663 t))
// on [0, 1], 1.5e-3 rad): only a first guess of the sector, which the planes' own test then settles.
double roughTurn(double x_m, double y_m) noexcept {
  const double ax = std::fabs(x_m), ay = std::fabs(y_m);
  const double t = std::min(ax, ay) / std::max(ax, ay);  // (off the axis: the larger is > 0)
  double a = t * (0.25 * c_pi + (1.0 - t) * (0.2447 + 0.0663 * t));
  if (ay > ax) a = 0.5 * c_pi - a;
  if (x_m < 0.0) a = c_pi - a;
  if (y_m < 0.0) a = 2.0 * c_pi - a;
  return a * (0.5 / c_pi);
}

// f_theta(j | annulus) of voidage.h for a centre (x, y) off the axis: cap fractions of the
// distances to the sectors' bounding half-planes, stretched near the axis.
class SectorSplit {
 public:
  SectorSplit(std::span<const SectorPlane> planes, double x_m, double y_m, double rc, double radius,
              double invRadius) noexcept
      : planes_(planes),
        n_(static_cast<int>(planes.size())),
        x_(x_m),
        y_(y_m),
        invRadius_(invRadius),
        stretch_(rc < radius ? (radius - rc) / (rc * rc * rc) : 0.0) {
    // The sector holding the centre: the j with u_j <= 0 < u_{j+1} (u below), from a rough angle.
    int j = std::min(static_cast<int>(roughTurn(x_m, y_m) * n_), n_ - 1);
    for (int step = 0; step < n_; ++step) {  // (one step at most: the rough angle is within 3e-4 turn)
      if (planes_[j].distanceAhead(x_, y_) > 0.0)
        j = previous(j);
      else if (planes_[next(j)].distanceAhead(x_, y_) <= 0.0)
        j = next(j);
      else
        break;
    }
    centre_ = j;
  }

  int centre() const noexcept { return centre_; }
  int next(int j) const noexcept { return j + 1 == n_ ? 0 : j + 1; }
  int previous(int j) const noexcept { return j == 0 ? n_ - 1 : j - 1; }
  int sectors() const noexcept { return n_; }
  double distanceAhead(int j) const noexcept { return planes_[j].distanceAhead(x_, y_); }  // d_j (m)

  // Fraction of the sphere behind (clockwise of) plane j, capBelow(u_j), where
  //   d_j = x sin theta_j - y cos theta_j = r_c sin(theta_j - theta_c)
  // is the signed distance from the plane (> 0 ahead) and u_j = d_j + (R - r_c) (d_j / r_c)^3 stretches
  // it near the axis (r_c < R only) so that u_j = +-R where the plane passes to the far side of the
  // axis. A half-plane on the far side (cos(theta_j - theta_c) <= 0) lies wholly ahead (`ahead`:
  // fraction 1) or behind (0); for r_c >= R the caps reach 0 or 1 before that side. So every
  // fraction is continuous in the centre, and monotone along the planes counter-clockwise.
  double behind(int j, bool ahead) const noexcept {
    const SectorPlane& p = planes_[j];
    if (!(p.alongPlane(x_, y_) > 0.0)) return ahead ? 1.0 : 0.0;
    const double d = p.distanceAhead(x_, y_);
    return capBelow(d + stretch_ * d * d * d, invRadius_);
  }

 private:
  std::span<const SectorPlane> planes_;
  int n_;
  double x_, y_, invRadius_;
  double stretch_;  // (R - r_c) / r_c^3 for r_c < R, else 0 (m^-2)
  int centre_ = 0;
};

// Appends f_theta(j | annulus) of voidage.h over `sectors` sectors: the sector split above mixed
// with an even split (split may be null only for evenShare = 1, on the axis).
void sectorFactors(int sectors, const SectorSplit* split, double evenShare, std::vector<Factor>& out) {
  const double kernelShare = 1.0 - evenShare;
  if (evenShare > 0.0)
    for (int j = 0; j < sectors; ++j) out.push_back({j, evenShare / sectors});
  if (kernelShare <= 0.0) return;
  const auto add = [&](int j, double w) {
    if (!(w > 0.0)) return;
    if (evenShare > 0.0)
      out[out.size() - sectors + j].weight += kernelShare * w;
    else
      out.push_back({j, kernelShare * w});
  };
  // The centre's sector, then counter-clockwise until the caps reach 1, then clockwise until 0
  // (the half-planes within +-90 degrees of the centre: fewer than all sectors).
  const int j0 = split->centre();
  double lo = split->behind(j0, false), hi = split->behind(split->next(j0), true);
  add(j0, hi - lo);
  for (int j = split->next(j0), k = 1; hi < 1.0 && k < sectors; ++k, j = split->next(j)) {
    const double h = split->behind(split->next(j), true);
    add(j, h - hi);
    hi = h;
  }
  for (int j = split->previous(j0), k = 1; lo > 0.0 && k < sectors; ++k, j = split->previous(j)) {
    const double l = split->behind(j, false);
    add(j, lo - l);
    lo = l;
  }
}

// sphereFractionOutside with the centre's distance from the axis, rc, already in hand.
double fractionOutside(double domainRadius_m, double domainHeight_m, double rc, double z_m, double radius_m) noexcept {
  // Well inside (most spheres): every cap below is exactly 0.
  if (z_m > radius_m && z_m + radius_m < domainHeight_m && rc + radius_m < domainRadius_m) return 0.0;
  const double invRadius = 1.0 / radius_m;
  const double outside = capBelow(-z_m, invRadius) + (1.0 - capBelow(domainHeight_m - z_m, invRadius)) +
                         (1.0 - capBelow(domainRadius_m - rc, invRadius));
  return std::min(outside, 1.0);
}

// particleCellWeights, appending to `out` with the weights tagged by `particle`. For a sphere wholly
// inside one cell and the domain, *wholeSlack_m (if given) is set to how far its centre can move and
// still give exactly this one weight of 1 and nothing outside (the distance to the cell's nearest
// face, less R and a margin for rounding); else to -1.
double appendCellWeights(const CylindricalGrid& grid, double x_m, double y_m, double z_m, double radius_m,
                         std::uint32_t particle, std::vector<CellWeight>& out, double* wholeSlack_m = nullptr) {
  if (wholeSlack_m) *wholeSlack_m = -1.0;
  thread_local std::vector<Factor> layers, annuli, sectors;
  layers.clear();
  annuli.clear();
  const double invRadius = 1.0 / radius_m;
  const double rc = std::sqrt(x_m * x_m + y_m * y_m);  // (not hypot: |x|, |y| < 1 m cannot overflow)
  // Even split near the axis; no angle at all on it (hazard 22).
  const bool onAxis = rc < c_axisRadius_m;
  const double offAxis = rc < radius_m ? 1.0 - rc * invRadius : 0.0;
  const double evenShare = onAxis ? 1.0 : offAxis * std::sqrt(offAxis);  // (1 - r_c / R)^(3/2)
  slabFactors(z_m, radius_m, invRadius, grid.layerHeight_m(), grid.inverseLayerHeight_m(), grid.layers(), layers);
  slabFactors(rc, radius_m, invRadius, grid.annulusWidth_m(), grid.inverseAnnulusWidth_m(), grid.annuli(), annuli);
  const double outside = fractionOutside(grid.radius_m(), grid.height_m(), rc, z_m, radius_m);
  // Most spheres lie inside one layer and one annulus (cells are several diameters wide), and then
  // most inside one sector: one weight of exactly 1, what the products below would give.
  // (A sphere in one annulus but not one sector keeps this split for the products below.)
  std::optional<SectorSplit> oneAnnulusSplit;
  if (evenShare == 0.0 && layers.size() == 1 && annuli.size() == 1) {
    const int a = annuli[0].index;
    const SectorSplit& split = oneAnnulusSplit.emplace(grid.sectorPlanes(a), x_m, y_m, rc, radius_m, invRadius);
    const int j = split.centre();
    if (split.behind(j, false) == 0.0 && split.behind(split.next(j), true) == 1.0) {
      const int k = layers[0].index;
      out.push_back({static_cast<std::uint32_t>(grid.flatIndex({a, j, k})), particle, 1.0});
      if (wholeSlack_m && outside == 0.0) {
        // Every split above is a cap of a distance that changes by at most |dx| when the centre
        // moves by dx (the planes z = k dz, the circles r = a dr as planes, the sector planes; the
        // domain's bounds among them): the sphere stays whole while |dx| < the nearest less R.
        // The margin covers rounding in those distances and in s / R (~1e-16 relative).
        const double dz = grid.layerHeight_m(), dr = grid.annulusWidth_m();
        const double nearest = std::min({z_m - k * dz, (k + 1) * dz - z_m, rc - a * dr, (a + 1) * dr - rc,
                                         -split.distanceAhead(j), split.distanceAhead(split.next(j))});
        *wholeSlack_m = nearest - radius_m * (1.0 + 1e-9);
      }
      return outside;
    }
  }
  const std::size_t begin = out.size();
  double sum = 0.0;
  for (const Factor& a : annuli) {
    sectors.clear();
    if (onAxis) {  // the even split alone: no angle at all on the axis (hazard 22)
      sectorFactors(grid.sectors(a.index), nullptr, evenShare, sectors);
    } else if (oneAnnulusSplit) {
      sectorFactors(grid.sectors(a.index), &*oneAnnulusSplit, evenShare, sectors);
    } else {
      const SectorSplit split(grid.sectorPlanes(a.index), x_m, y_m, rc, radius_m, invRadius);
      sectorFactors(grid.sectors(a.index), &split, evenShare, sectors);
    }
    for (const Factor& k : layers)
      for (const Factor& s : sectors) {
        const double w = k.weight * a.weight * s.weight;
        if (!(w > 0.0)) continue;
        const std::size_t cell = grid.flatIndex({a.index, s.index, k.index});
        out.push_back({static_cast<std::uint32_t>(cell), particle, w});
        sum += w;
      }
  }
  const double invSum = 1.0 / sum;
  for (std::size_t e = begin; e < out.size(); ++e) out[e].weight *= invSum;
  return outside;
}

}  // namespace

double particleCellWeights(const CylindricalGrid& grid, double x_m, double y_m, double z_m, double radius_m,
                           std::vector<CellWeight>& out) {
  out.clear();
  return appendCellWeights(grid, x_m, y_m, z_m, radius_m, 0, out);
}

double sphereFractionOutside(double domainRadius_m, double domainHeight_m, double x_m, double y_m, double z_m,
                             double radius_m) noexcept {
  const double rc = std::sqrt(x_m * x_m + y_m * y_m);  // (not hypot: |x|, |y| < 1 m cannot overflow)
  return fractionOutside(domainRadius_m, domainHeight_m, rc, z_m, radius_m);
}

namespace {
constexpr ChoiceTable<VoidageMethod, 2> c_voidageMethodNames{
    {{"analytic", VoidageMethod::analytic}, {"voidage_grid", VoidageMethod::voidageGrid}}};
}  // namespace

VoidageOptions VoidageOptions::fromScene(const Scene& scene) {
  VoidageOptions o;
  o.method = scene.getChoice("fluid.voidage_method", c_voidageMethodNames);
  o.voidageGridRadial_m = scene.getDouble("fluid.voidage_grid_radial_m");
  o.voidageGridAxial_m = scene.getDouble("fluid.voidage_grid_axial_m");
  o.origin = scene.source();
  return o;
}

VoidageField::VoidageField(const CylindricalGrid& grid, const VoidageOptions& options)
    : grid_(&grid), cellVolume_m3_(grid.cellVolume_m3()), offsets_{0}, solid_(grid.cellCount(), 0.0) {
  if (options.method == VoidageMethod::voidageGrid)
    voidageGrid_ = std::make_shared<const VoidageGrid>(grid, options.voidageGridRadial_m, options.voidageGridAxial_m,
                                                       options.origin);
}

void VoidageField::update(const ParticleSpheres& spheres) {
  const std::size_t n = spheres.size();
  const int threads = n < c_minParallelSpheres ? 1 : omp_get_max_threads();
  // Buffers keep their capacity from update to update (no allocation or page faults per step).
  if (chunkEntries_.size() < static_cast<std::size_t>(threads)) chunkEntries_.resize(threads);
  counts_.resize(n);
  outsideFraction_.resize(n);
  particleVolume_.resize(n);
  if (!voidageGrid_) wholeCell_.resize(n);
  offsets_.resize(n + 1);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
    thread_local std::vector<CellWeight> one;
    // A local vector (its buffer taken from, and given back to, chunkEntries_[t]): the vectors'
    // headers sit side by side in chunkEntries_, so pushing through a reference to them would
    // share a cache line between the threads on every particle (false sharing).
    std::vector<CellWeight> mine;
    mine.swap(chunkEntries_[t]);
    mine.clear();
    for (std::size_t p = begin; p < end; ++p) {
      const double r = spheres.radius_m[p];
      const std::size_t before = mine.size();
      if (voidageGrid_) {
        outsideFraction_[p] = voidageGrid_->fluidCellWeights(spheres.x_m[p], spheres.y_m[p], spheres.z_m[p], r, one);
        for (CellWeight& w : one) w.particle = static_cast<std::uint32_t>(p);
        mine.insert(mine.end(), one.begin(), one.end());
      } else {
        const double x = spheres.x_m[p], y = spheres.y_m[p], z = spheres.z_m[p];
        WholeCell& whole = wholeCell_[p];
        const double dx = x - whole.x_m, dy = y - whole.y_m, dz = z - whole.z_m;
        if (r == whole.radius_m && dx * dx + dy * dy + dz * dz < whole.slack2_m2) {
          // Still well inside the cell it was wholly in: the weight and outside fraction that
          // appendCellWeights would give (the same bits), without the splits.
          mine.push_back({whole.cell, static_cast<std::uint32_t>(p), 1.0});
          outsideFraction_[p] = 0.0;
        } else {
          double slack = -1.0;
          outsideFraction_[p] = appendCellWeights(*grid_, x, y, z, r, static_cast<std::uint32_t>(p), mine, &slack);
          whole = slack > 0.0 ? WholeCell{x, y, z, r, slack * slack, mine.back().cell} : WholeCell{};
        }
      }
      particleVolume_[p] = sphereVolume(r);
      counts_[p] = mine.size() - before;
    }
    chunkEntries_[t].swap(mine);
  }
  offsets_[0] = 0;
  for (std::size_t p = 0; p < n; ++p) offsets_[p + 1] = offsets_[p] + counts_[p];
  entries_.resize(offsets_[n]);
  // Each thread's chunk goes to its particles' place (chunk t holds particles [n t / nt, n (t+1) / nt)).
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int t = 0; t < threads; ++t) {
    const std::size_t begin = n * t / threads;
    std::copy(chunkEntries_[t].begin(), chunkEntries_[t].end(),
              entries_.begin() + static_cast<std::ptrdiff_t>(offsets_[begin]));
  }
  // Solid volume per cell, the same bits for any thread count.
  spreadInBlocks<1>(
      *this, solid_.size(), [&](std::size_t p) { return std::array<double, 1>{particleVolume_[p]}; }, {solid_.data()},
      solidScratch_);
}

std::vector<double> VoidageField::voidages() const {
  std::vector<double> eps(solid_.size());
  for (std::size_t c = 0; c < solid_.size(); ++c) eps[c] = voidage(c);
  return eps;
}

double VoidageField::interpolate(std::size_t particle, std::span<const double> cellField) const noexcept {
  double q = 0.0;
  for (const CellWeight& e : weights(particle)) q += e.weight * cellField[e.cell];
  return q;
}

VoidageStats VoidageField::stats(double flagBelow) const {
  VoidageStats s;
  if (solid_.empty()) return s;
  double sum = 0.0;
  s.minVoidage = s.maxVoidage = voidage(0);
  for (std::size_t c = 0; c < solid_.size(); ++c) {
    const double eps = voidage(c);
    s.minVoidage = std::min(s.minVoidage, eps);
    s.maxVoidage = std::max(s.maxVoidage, eps);
    s.cellsBelowMinimum += eps < flagBelow;
    sum += eps;
  }
  s.meanVoidage = sum / static_cast<double>(solid_.size());
  for (std::size_t p = 0; p < outsideFraction_.size(); ++p)
    if (outsideFraction_[p] > 0.0) {
      ++s.particlesOutsideGrid;
      s.volumeOutsideGrid_m3 += outsideFraction_[p] * particleVolume_[p];
    }
  return s;
}

}  // namespace fbmr::fluid
