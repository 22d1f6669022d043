// The gas solver's least-squares stencils (least_squares_stencils.h): a linear pressure and a
// uniform velocity of any direction are read exactly in every cell of the paper grid (Table 4:
// 5 annuli, 23 layers) and of 1- and 2-annulus grids (axis sectors, non-conforming annulus
// interfaces, bottom and top layers), and the parallel loops give the bits of one thread.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "simulate/fluid/gas_solver.h"

namespace fbmr::fluid {
namespace {

struct GridCase {
  int annuli, layers;
};
// The paper grid (scenes/paper.toml's [fluid]) and the smallest grids, whose cells all touch the
// axis or the wall.
const GridCase c_grids[] = {{5, 23}, {1, 16}, {2, 6}};

CylindricalGrid gridOf(const GridCase& g) { return CylindricalGrid(g.annuli, 4.4e-3, g.layers, 5e-3); }

GasConfig configFor(const CylindricalGrid& grid) {
  GasConfig c;
  c.gravity_m_s2 = 0.0;
  c.inletInterstitial_m_s.assign(grid.annuli(), 0.0);
  return c;
}

double coefficient(std::uint64_t seed, std::uint64_t k, double scale) {
  return scale * (2.0 * uniform01(seed, RngStream::packing, k) - 1.0);
}

TEST(GasGradients, LinearPressureIsReadExactlyInEveryCell) {
  for (const GridCase& g : c_grids) {
    const CylindricalGrid grid = gridOf(g);
    GasSolver gas(grid, configFor(grid));
    std::vector<double> eps(grid.cellCount());
    for (std::size_t c = 0; c < eps.size(); ++c) eps[c] = 0.4 + 0.5 * uniform01(5, RngStream::packing, c);
    gas.setVoidage(eps);  // the gradient is of p, whatever the voidage
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      // p = a + b x + c y + d z, |grad p| up to 1e4 Pa/m; a keeps p > 0 over the grid.
      const double a = 3e3, b = coefficient(seed, 0, 1e4), cy = coefficient(seed, 1, 1e4),
                   d = coefficient(seed, 2, 1e4);
      const double norm = std::sqrt(b * b + cy * cy + d * d);
      std::vector<double> p(grid.cellCount()), zero(grid.cellCount(), 0.0);
      for (std::size_t c = 0; c < p.size(); ++c) {
        const Vec3d& x = gas.faces().centroids()[c];
        p[c] = a + b * x.x + cy * x.y + d * x.z;
      }
      gas.setState(p, zero, zero, zero);
      const auto gx = gas.pressureGradientX(), gy = gas.pressureGradientY(), gz = gas.pressureGradientZ();
      double worst = 0.0;
      for (std::size_t c = 0; c < p.size(); ++c)
        worst = std::max(worst, std::hypot(gx[c] - b, gy[c] - cy, gz[c] - d) / norm);
      EXPECT_LT(worst, 1e-12) << g.annuli << " annuli, " << g.layers << " layers, seed " << seed;
    }
  }
}

TEST(GasGradients, UniformVelocityOfAnyDirectionIsReconstructedExactlyInEveryCell) {
  for (const GridCase& g : c_grids) {
    const CylindricalGrid grid = gridOf(g);
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Vec3d u{coefficient(seed, 3, 1.0), coefficient(seed, 4, 1.0), coefficient(seed, 5, 1.0)};
      const double speed = std::hypot(u.x, u.y, u.z), voidage = 0.6;
      GasConfig config = configFor(grid);
      // The inlet's superficial mass flux rho eps_in u_in equals the flow's m_z = eps rho u_z.
      config.inletInterstitial_m_s.assign(grid.annuli(), voidage * u.z / config.inletVoidage);
      GasSolver gas(grid, config);
      gas.setVoidage(std::vector<double>(grid.cellCount(), voidage));
      const std::size_t n = grid.cellCount();
      gas.setState(std::vector<double>(n, 1e5), std::vector<double>(n, u.x), std::vector<double>(n, u.y),
                   std::vector<double>(n, u.z));
      gas.updateFields();
      const auto rx = gas.reconstructedVelocityX(), ry = gas.reconstructedVelocityY(),
                 rz = gas.reconstructedVelocityZ();
      double worst = 0.0;
      for (std::size_t c = 0; c < n; ++c)
        worst = std::max(worst, std::hypot(rx[c] - u.x, ry[c] - u.y, rz[c] - u.z) / speed);
      EXPECT_LT(worst, 1e-12) << g.annuli << " annuli, " << g.layers << " layers, seed " << seed;
    }
  }
}

TEST(GasGradients, LinearPressureLeavesTheMassFluxDissipationAtZero) {
  // The Rhie-Chow term of the mass flux is a third difference of p with the least-squares
  // gradients: for a linear p it vanishes on every face, so with u = 0 no mass moves.
  const CylindricalGrid grid = gridOf(c_grids[0]);
  GasSolver gas(grid, configFor(grid));
  std::vector<double> p(grid.cellCount()), zero(grid.cellCount(), 0.0);
  for (std::size_t c = 0; c < p.size(); ++c) {
    const Vec3d& x = gas.faces().centroids()[c];
    p[c] = 1e5 + 3e3 * x.x - 2e3 * x.y + 5e3 * x.z;
  }
  gas.setState(p, zero, zero, zero);
  const GasSolver::Residual r = gas.residual();
  // Scale: a third difference of 1 Pa on each face of a cell gives xi / c_T sum_f A_f / V ~ 0.5
  // kg m^-3 s^-1; the round-off of p ~ 1e5 Pa (2e-11 Pa) gives ~1e-11, a 1 % error of the gradient
  // in a cell (0.2 Pa over a centroid distance) ~0.1. The bottom and top layers exchange mass with
  // the inlet and the outlet state: skipped.
  const std::size_t interiorCells = grid.cellsPerLayer() * (grid.layers() - 1);
  double worst = 0.0;
  for (std::size_t c = grid.cellsPerLayer(); c < interiorCells; ++c) worst = std::max(worst, std::abs(r.mass[c]));
  EXPECT_LT(worst, 1e-10);
}

TEST(GasGradients, OneAndTwoThreadsGiveTheSameBits) {
  const CylindricalGrid grid = gridOf(c_grids[0]);  // 2300 cells: the loops run in parallel
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    GasConfig config = configFor(grid);
    config.inletInterstitial_m_s.assign(grid.annuli(), 0.8);
    GasSolver gas(grid, config);
    const std::size_t n = grid.cellCount();
    std::vector<double> eps(n), p(n), ux(n), uy(n), uz(n);
    for (std::size_t c = 0; c < n; ++c) {
      eps[c] = 0.4 + 0.5 * uniform01(7, RngStream::packing, c);
      p[c] = 1e5 + 50.0 * uniform01(8, RngStream::packing, c);
      ux[c] = 0.1 * uniform01(9, RngStream::packing, c), uy[c] = -0.1 * uniform01(10, RngStream::packing, c);
      uz[c] = 0.3;
    }
    gas.setVoidage(eps);
    gas.setState(p, ux, uy, uz);
    for (int s = 0; s < 20; ++s) gas.step();
    gas.updateFields();
    const GasState& state = gas.state();
    std::vector<double> out;
    for (const std::span<const double> field :
         {std::span<const double>(state.alpha), std::span<const double>(state.mx), std::span<const double>(state.mz),
          gas.reconstructedVelocityX(), gas.reconstructedVelocityZ(), gas.pressureGradientX()})
      out.insert(out.end(), field.begin(), field.end());
    return out;
  };
  const std::vector<double> one = run(1), two = run(2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_TRUE(std::equal(one.begin(), one.end(), two.begin()));
}

TEST(GasGradients, OneLayerIsAnInputError) {
  const CylindricalGrid grid(2, 4.4e-3, 1, 5e-3);
  EXPECT_THROW(GasSolver(grid, configFor(grid)), InputError);
}

}  // namespace
}  // namespace fbmr::fluid
