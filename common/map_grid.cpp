#include "common/map_grid.h"

#include <cstdio>

#include "common/scene.h"

namespace fbmr {

MapGrid MapGrid::fromScene(const Scene& scene) {
  MapGrid g;
  g.nx = static_cast<int>(scene.getInt("map.nx"));
  g.nz = static_cast<int>(scene.getInt("map.nz"));
  g.pixelX_m = scene.getDouble("map.pixel_x_m");
  g.pixelZ_m = scene.getDouble("map.pixel_z_m");
  return g;
}

std::string MapGrid::describe() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%d x %d pixels of %.4g mm x %.4g mm", nx, nz, pixelX_m * 1e3, pixelZ_m * 1e3);
  return buf;
}

}  // namespace fbmr
