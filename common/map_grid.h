// The one map grid shared by mrsim, average and compare (docs/mr-sequence.md, "Grid").
//
// Pixel (m, n), m = 0..nx-1 along x, n = 0..nz-1 along z, has its centre at
//   x_m = (m - (nx-1)/2) * dx,   z_n = (n + 1/2) * dz,
// so pixel edges meet the tube axis (x = 0) and the distributor (z = 0). A point belongs to the
// pixel whose half-open interval [edge_m, edge_m+1) holds it; a point exactly on an edge belongs
// to the pixel above/right of it. Maps are stored row-major as [n][m] (nz x nx).
#pragma once

#include <cstdint>
#include <string>

namespace fbmr {

class Scene;

struct MapGrid {
  int nx = 64;
  int nz = 64;
  double pixelX_m = 0.94e-3;
  double pixelZ_m = 1.04e-3;

  static MapGrid fromScene(const Scene& scene);

  double xMin_m() const noexcept { return -0.5 * nx * pixelX_m; }  // left edge of pixel 0
  double zMin_m() const noexcept { return 0.0; }                   // the distributor
  double centreX_m(int m) const noexcept { return (m - 0.5 * (nx - 1)) * pixelX_m; }
  double centreZ_m(int n) const noexcept { return (n + 0.5) * pixelZ_m; }
  std::size_t pixelCount() const noexcept { return static_cast<std::size_t>(nx) * nz; }
  std::size_t flatIndex(int m, int n) const noexcept { return static_cast<std::size_t>(n) * nx + m; }

  // Flat index [n * nx + m] of the pixel holding (x, z), or -1 outside the grid.
  std::int64_t pixelOf(double x_m, double z_m) const noexcept {
    // Measured from the axis and the plate, so that x = 0 and z = 0 fall exactly on an edge.
    const double fm = x_m / pixelX_m + 0.5 * nx;
    const double fn = z_m / pixelZ_m;
    if (!(fm >= 0.0 && fn >= 0.0)) return -1;  // also rejects NaN
    const auto m = static_cast<std::int64_t>(fm);
    const auto n = static_cast<std::int64_t>(fn);
    if (m >= nx || n >= nz) return -1;
    return n * nx + m;
  }

  bool operator==(const MapGrid& o) const noexcept {
    return nx == o.nx && nz == o.nz && pixelX_m == o.pixelX_m && pixelZ_m == o.pixelZ_m;
  }
  std::string describe() const;  // "64 x 64 pixels of 0.94 mm x 1.04 mm"
};

}  // namespace fbmr
