#include "simulate/fluid/cell_corners.h"

namespace fbmr::fluid {

namespace {
// Corner points of one z level: the axis, then per annulus i its N_theta,i outer corners (radius
// (i + 1) dr) and, for i >= 1, its N_theta,i inner corners (radius i dr). Point indices within the level.
struct LevelLayout {
  std::vector<std::size_t> outerFirst, innerFirst;  // [annulus]
  std::size_t points = 0;
};

LevelLayout levelLayout(const CylindricalGrid& grid) {
  LevelLayout l;
  l.points = 1;
  for (int i = 0; i < grid.annuli(); ++i) {
    l.outerFirst.push_back(l.points);
    l.points += grid.sectors(i);
    l.innerFirst.push_back(i == 0 ? 0 : l.points);
    if (i > 0) l.points += grid.sectors(i);
  }
  return l;
}

void appendLevel(const CylindricalGrid& grid, double z_m, std::vector<double>& points) {
  points.insert(points.end(), {0.0, 0.0, z_m});
  const double dr = grid.annulusWidth_m();
  for (int i = 0; i < grid.annuli(); ++i) {
    const auto planes = grid.sectorPlanes(i);
    for (int ring = 0; ring < (i == 0 ? 1 : 2); ++ring) {
      const double r = (ring == 0 ? i + 1 : i) * dr;
      for (const SectorPlane& p : planes) points.insert(points.end(), {r * p.cos, r * p.sin, z_m});
    }
  }
}
}  // namespace

GasGridGeometry cellCorners(const CylindricalGrid& grid) {
  GasGridGeometry g;
  g.annuli = grid.annuli();
  g.layers = grid.layers();
  g.annulusWidth_m = grid.annulusWidth_m();
  g.layerHeight_m = grid.layerHeight_m();
  g.cells = grid.cellCount();
  for (int level = 0; level <= grid.layers(); ++level) appendLevel(grid, level * grid.layerHeight_m(), g.points_m);
  const LevelLayout l = levelLayout(grid);
  for (int layer = 0; layer < grid.layers(); ++layer) {
    const auto bottom = static_cast<std::int64_t>(layer * l.points), top = bottom + static_cast<std::int64_t>(l.points);
    for (int i = 0; i < grid.annuli(); ++i) {
      const int n = grid.sectors(i);
      for (int j = 0; j < n; ++j) {
        const int next = (j + 1) % n;
        const auto outer0 = static_cast<std::int64_t>(l.outerFirst[i] + j);
        const auto outer1 = static_cast<std::int64_t>(l.outerFirst[i] + next);
        if (i == 0) {
          g.topology.insert(g.topology.end(),
                            {c_xdmfWedge, bottom, bottom + outer1, bottom + outer0, top, top + outer1, top + outer0});
          continue;
        }
        const auto inner0 = static_cast<std::int64_t>(l.innerFirst[i] + j);
        const auto inner1 = static_cast<std::int64_t>(l.innerFirst[i] + next);
        g.topology.push_back(c_xdmfHexahedron);
        for (const std::int64_t level : {bottom, top})
          g.topology.insert(g.topology.end(), {level + inner0, level + outer0, level + outer1, level + inner1});
      }
    }
  }
  return g;
}

}  // namespace fbmr::fluid
