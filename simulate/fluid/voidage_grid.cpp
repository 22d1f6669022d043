#include "simulate/fluid/voidage_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "common/constants.h"
#include "common/errors.h"
#include "common/format.h"

namespace fbmr::fluid {
namespace {

// R / w must be an integer within this; also the fraction of a fine cell count by which the fine
// layers may fall short of the fluid height before another layer is added.
constexpr double c_integerTolerance = 1e-6;
// Fine planes closer than this fraction of the smaller cell size to a fluid plane are moved onto it.
constexpr double c_snapFraction = 1e-6;

std::string prefixed(const std::string& origin, const std::string& message) {
  return origin.empty() ? message : origin + ": " + message;
}

CylindricalGrid makeFineGrid(const CylindricalGrid& fluid, double width_m, double height_m, const std::string& origin) {
  const std::string radialKey = "fluid.voidage_grid_radial_m = " + formatNumber(width_m) + " m";
  const std::string axialKey = "fluid.voidage_grid_axial_m = " + formatNumber(height_m) + " m";
  if (!(width_m > 0.0) || !std::isfinite(width_m)) throw InputError(prefixed(origin, radialKey + ": must be positive"));
  if (!(height_m > 0.0) || !std::isfinite(height_m))
    throw InputError(prefixed(origin, axialKey + ": must be positive"));
  const double ratio = fluid.radius_m() / width_m;
  const double annuli = std::round(ratio);
  if (annuli < 1.0 || std::fabs(ratio - annuli) > c_integerTolerance)
    throw InputError(prefixed(origin, radialKey + " does not divide the fluid grid radius " +
                                          formatNumber(fluid.radius_m()) + " m (R / w = " + formatNumber(ratio) +
                                          ", not an integer within 1e-6)"));
  const double layers = std::max(1.0, std::ceil(fluid.height_m() / height_m - c_integerTolerance));
  const double cells = 4.0 * annuli * annuli * layers;
  if (cells > static_cast<double>(c_maxVoidageGridCells))
    throw InputError(prefixed(origin, radialKey + " and " + axialKey + " give a voidage grid of " +
                                          formatNumber(cells) + " cells, more than the " +
                                          std::to_string(c_maxVoidageGridCells) + " allowed"));
  return CylindricalGrid(static_cast<int>(annuli), fluid.radius_m() / annuli, static_cast<int>(layers), height_m);
}

// Fine plane `x` moved onto the nearest fluid plane m * spacing (0 <= m <= planes) if within `tolerance`.
double snapped(double x, double spacing, int planes, double tolerance) noexcept {
  const double m = std::clamp(std::round(x / spacing), 0.0, static_cast<double>(planes));
  return std::fabs(x - m * spacing) <= tolerance ? m * spacing : x;
}

// Fine-cell planes along one axis (count + 1 of them, `width` apart), snapped onto the fluid planes.
std::vector<double> finePlanes(int count, double width, int fluidCount, double fluidWidth) {
  const double tolerance = c_snapFraction * std::min(width, fluidWidth);
  std::vector<double> planes(count + 1);
  for (int k = 0; k <= count; ++k) planes[k] = snapped(k * width, fluidWidth, fluidCount, tolerance);
  return planes;
}

struct Interval {
  int index;      // fluid annulus or layer
  double lo, hi;  // overlap with the fine cell
};

// The fluid slabs [j w, (j+1) w), j < n, that [lo, hi) overlaps with positive length.
void slabOverlaps(double lo, double hi, double w, int n, std::vector<Interval>& out) {
  out.clear();
  const int first = std::clamp(static_cast<int>(std::floor(lo / w)) - 1, 0, n - 1);
  const int last = std::clamp(static_cast<int>(std::floor(hi / w)) + 1, 0, n - 1);
  for (int j = first; j <= last; ++j) {
    const double a = std::max(lo, j * w), b = std::min(hi, (j + 1) * w);
    if (b > a) out.push_back({j, a, b});
  }
}

}  // namespace

VoidageGrid::VoidageGrid(const CylindricalGrid& fluidGrid, double radialWidth_m, double axialHeight_m,
                         const std::string& origin)
    : fine_(makeFineGrid(fluidGrid, radialWidth_m, axialHeight_m, origin)),
      fluidCells_(fluidGrid.cellCount()),
      fluidRadius_m_(fluidGrid.radius_m()),
      fluidHeight_m_(fluidGrid.height_m()) {
  buildTable(fluidGrid);
}

void VoidageGrid::buildTable(const CylindricalGrid& fluid) {
  std::vector<double> rPlanes =
      finePlanes(fine_.annuli(), fine_.annulusWidth_m(), fluid.annuli(), fluid.annulusWidth_m());
  rPlanes.back() = fluid.radius_m();  // the same wall
  const std::vector<double> zPlanes =
      finePlanes(fine_.layers(), fine_.layerHeight_m(), fluid.layers(), fluid.layerHeight_m());
  rowBegin_.assign(1, 0);
  table_.clear();
  inDomain_m3_.clear();
  std::vector<Interval> layers, annuli;
  std::vector<FineCellOverlap> row;
  for (int k = 0; k < fine_.layers(); ++k) {
    slabOverlaps(zPlanes[k], std::min(zPlanes[k + 1], fluid.height_m()), fluid.layerHeight_m(), fluid.layers(), layers);
    for (int a = 0; a < fine_.annuli(); ++a) {
      slabOverlaps(rPlanes[a], rPlanes[a + 1], fluid.annulusWidth_m(), fluid.annuli(), annuli);
      const std::int64_t nFine = fine_.sectors(a);
      for (std::int64_t j = 0; j < nFine; ++j) {
        // Fine sector j spans [j nFluid, (j+1) nFluid) and fluid sector m [m nFine, (m+1) nFine), in
        // units of one turn / (nFine nFluid).
        row.clear();
        for (const Interval& z : layers)
          for (const Interval& r : annuli) {
            const std::int64_t nFluid = fluid.sectors(r.index);
            const double unit_rad = 2.0 * c_pi / static_cast<double>(nFine * nFluid);
            const double radial_m2 = 0.5 * (r.hi * r.hi - r.lo * r.lo), axial_m = z.hi - z.lo;
            const std::int64_t begin = j * nFluid, end = (j + 1) * nFluid;
            for (std::int64_t m = begin / nFine; m * nFine < end; ++m) {
              const std::int64_t units = std::min(end, (m + 1) * nFine) - std::max(begin, m * nFine);
              if (units <= 0) continue;
              const std::size_t cell = fluid.flatIndex({r.index, static_cast<int>(m), z.index});
              const double volume_m3 = static_cast<double>(units) * unit_rad * radial_m2 * axial_m;
              row.push_back({static_cast<std::uint32_t>(cell), volume_m3, 0.0});
            }
          }
        std::sort(row.begin(), row.end(),
                  [](const FineCellOverlap& p, const FineCellOverlap& q) { return p.fluidCell < q.fluidCell; });
        double volume_m3 = 0.0;
        for (const FineCellOverlap& o : row) volume_m3 += o.volume_m3;
        if (!(volume_m3 > 0.0))
          throw std::logic_error("voidage grid: fine cell " + std::to_string(rowBegin_.size() - 1) +
                                 " lies outside the fluid domain");
        for (FineCellOverlap& o : row) o.fraction = o.volume_m3 / volume_m3;
        table_.insert(table_.end(), row.begin(), row.end());
        rowBegin_.push_back(table_.size());
        inDomain_m3_.push_back(volume_m3);
      }
    }
  }
}

double VoidageGrid::fluidCellWeights(double x_m, double y_m, double z_m, double radius_m,
                                     std::vector<CellWeight>& out) const {
  thread_local std::vector<CellWeight> fineWeights;
  particleCellWeights(fine_, x_m, y_m, z_m, radius_m, fineWeights);
  out.clear();
  for (const CellWeight& f : fineWeights)
    for (const FineCellOverlap& o : overlaps(f.cell)) {
      const double w = f.weight * o.fraction;
      if (!(w > 0.0)) continue;
      const auto same =
          std::find_if(out.begin(), out.end(), [&](const CellWeight& e) { return e.cell == o.fluidCell; });
      if (same == out.end())
        out.push_back({o.fluidCell, 0, w});
      else
        same->weight += w;
    }
  std::sort(out.begin(), out.end(), [](const CellWeight& p, const CellWeight& q) { return p.cell < q.cell; });
  double sum = 0.0;
  for (const CellWeight& e : out) sum += e.weight;
  for (CellWeight& e : out) e.weight /= sum;
  return sphereFractionOutside(fluidRadius_m_, fluidHeight_m_, x_m, y_m, z_m, radius_m);
}

}  // namespace fbmr::fluid
