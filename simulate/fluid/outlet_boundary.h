// The gas outlet at z = H (docs/physics.md 8.1): one boundary state (rho_b, u_x,b, u_y,b, w_b) per
// top face, advanced with the cells by the same AB3 step.
//
// Characteristic (3D NSCBC, partially non-reflecting), per top face over the top cell's half
// thickness h, with c = c_T and p_b = c^2 rho_b:
//   L+ = (w + c) (dp/dz + rho c dw/dz)                    outgoing acoustic wave, one-sided from the cell
//   L- = K (p_b - p_inf) + rho c g,  K = sigma (1 - M^2) c / H   incoming wave: relaxed to p_inf; the
//        rho c g keeps the hydrostatic state with p_b = p_inf steady (without it the outlet settles
//        rho c g / K = 5 Pa above p_inf)
//   d rho_b/dt = -(L+ + L-) / (2 c^2) + T_rho,   d w_b/dt = -(L+ - L-) / (2 rho c) + T_w - g
//   d u_t,b/dt = -w (u_t,b - u_t,cell) / h + T_t where w > 0 (carried out); -K u_t,b on back-flow
// T_*: the transverse terms, the in-plane parts of the top cell's balance as primitive rates
// (the top layer's in-plane fluxes, filled by the gas solver into transverse()).
// Fixed pressure (comparison only, hazard 15): p_b = p_inf and the top cell's velocity, which
// reflects acoustic waves.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "common/h5.h"
#include "simulate/ab3.h"
#include "simulate/fluid/gas_faces.h"

namespace fbmr::fluid {

enum class OutletKind {
  characteristic,  // NSCBC, partially non-reflecting (docs/physics.md 8.1)
  fixedPressure,   // p_b = p_infinity, zero-gradient velocity: reflects acoustic waves (comparison only)
};

// The outlet's settings (from GasConfig).
struct OutletSettings {
  OutletKind kind = OutletKind::characteristic;
  double pressure_pa = 1e5;  // p_infinity
  double relaxation = 0.25;  // sigma
  double soundSpeed_m_s = 0.0, gravity_m_s2 = 9.81, height_m = 0.0;
};

// What the outlet reads of the cells, per cell (flat cell order).
struct OutletCells {
  std::span<const double> pressure_pa, ux_m_s, uy_m_s, uz_m_s, alpha_kg_m3, voidage;
};

class OutletBoundary {
 public:
  // At p_b = p_inf and at rest.
  OutletBoundary(const GasFaces& faces, const OutletSettings& settings);

  std::size_t size() const noexcept { return density_.size(); }
  double density_kg_m3(std::size_t t) const noexcept { return density_[t]; }
  double pressure_pa(std::size_t t) const noexcept { return c2_ * density_[t]; }
  Vec3d velocity_m_s(std::size_t t) const noexcept { return {ux_[t], uy_[t], w_[t]}; }
  // The mass flow out through top face t of a top cell of voidage eps (kg/s).
  double massFlow_kg_s(std::size_t t, double eps) const noexcept {
    return eps * density_[t] * w_[t] * top_[t].areaMagnitude_m2;
  }

  // p_b extrapolated linearly to z = H from the top two cells, the top cell's velocity.
  void setFromCells(std::span<const double> pressure_pa, std::span<const double> ux, std::span<const double> uy,
                    std::span<const double> uz);
  // p_b = p_inf on every face (the velocity kept).
  void toOutletPressure() noexcept;
  // Fixed pressure: p_inf and the top cells' velocity (what this kind holds at every state);
  // characteristic: nothing.
  void followCells(std::span<const double> ux, std::span<const double> uy, std::span<const double> uz);

  // The in-plane parts of the top cells' right-hand sides, per top face: mass (kg m^-3 s^-1) and
  // momentum (kg m^-2 s^-2), filled by the gas solver before computeRates.
  struct Transverse {
    std::vector<double> mass, mx, my, mz;
  };
  Transverse& transverse() noexcept { return transverse_; }

  // The boundary states' rates (the equations above) into the current slot of the history.
  void computeRates(const OutletCells& cells);
  // y += h (c0 f0 + c1 f1 + c2 f2) (characteristic only), then the history ages by one step.
  void advance(const Ab3Coefficients& ab3, double h);

  void save(hid_t group) const;
  void restore(hid_t group, const std::string& file);

 private:
  static constexpr int c_fields = 4;  // rho_b, u_x,b, u_y,b, w_b
  std::vector<BoundaryFace> top_;     // the top faces (GasFaces::top)
  std::size_t cellsPerLayer_;
  OutletSettings settings_;
  double c2_;
  std::vector<double> density_, ux_, uy_, w_;
  Transverse transverse_;
  // rates_[h][field][face]: h = 0 current, 1 previous, 2 the one before.
  std::array<std::array<std::vector<double>, c_fields>, 3> rates_;
};

}  // namespace fbmr::fluid
