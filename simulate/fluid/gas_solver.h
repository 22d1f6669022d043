// The gas phase: compressible, isothermal, volume-averaged (model A of docs/physics.md 5.1), finite
// volume on the constant-volume cylindrical grid (5.4) with Cartesian velocity components at cell
// centres, explicit AB3 in time (6.1) with Euler and AB2 start-up.
//
// Conserved variables per cell c (per unit cell volume): alpha = eps rho_g (kg/m^3) and
// m = eps rho_g u (kg m^-2 s^-1). eps is given from outside (the particles); p = c_T^2 alpha / eps.
//
//   V dalpha/dt = - sum_f mdot_f
//   V dm/dt     = - sum_f mdot_f u_upwind - eps_c V (grad p)_c + sum_f mu eps_f (u_R - u_L) A_f / d_f
//                 - F_particles,c + alpha g V
//
// Spatial scheme (docs/physics.md 5.4 leaves it open; chosen here, documented in ARCHITECTURE.md):
//   * mass flux: central, mdot_f = (m_L + m_R)/2 . S_f, plus a pressure dissipation of Rhie-Chow type
//     that removes the odd-even (checkerboard) pressure mode of collocated grids,
//       - D_f eps_f [ (p_R - p_L) - (grad p_L + grad p_R)/2 . d_LR ] A_f / |d_LR|,  D_f = xi |d_LR| / c_T,
//     a third-difference term that vanishes for any linear pressure (the hydrostatic column is exact);
//   * momentum dissipation: the central mass flux cannot see an odd-even mode of m either (it
//     appears behind a layered bed: cell eps u alternated 0.046 / 0.052 between layers); a face pressure
//       p_diss = - (xi_m c_T / 2) [ (m_R - m_L) . n - n . (G_L + G_R)/2 d_LR ],  G = grad m (least squares),
//     applied as a conservative momentum flux eps_f p_diss S_f, damps it at 2 xi_m c_T / dz and
//     vanishes for linear m (a uniform superficial flow through a layered bed is untouched);
//   * momentum advection: first-order upwind in the sign of mdot_f (robust at cell Reynolds numbers
//     of ~450; its numerical viscosity |u| d / 2 is far below the drag relaxation in the bed);
//   * pressure and momentum gradients: weighted least squares over the interior-face neighbours
//     (least_squares_stencils.h), exact for linear fields in every cell, so the third differences
//     above vanish for a linear p or m also in the axis sectors and at the annulus interfaces;
//   * viscous stress: the Laplacian part div(eps mu grad u) of div(eps tau) (docs/physics.md 5.1 lets the
//     code choose the eps placement; the transpose and dilatation terms are dropped, they vanish for
//     uniform eps and incompressible flow and are O(1e-3) of the drag here).
// Boundaries (docs/physics.md 8): full-slip wall (no mass or momentum flux, p_w = p_c); velocity inlet per
// annulus with the superficial mass flux rho_c eps_in u_in (8.2), face pressure extrapolated linearly
// from the two bottom cells (the bottom cells' gradients are one-sided, the top cells' include the
// outlet state); characteristic outlet (8.1) with one boundary state (rho_b, u_b) per top
// face advanced by the same AB3 step, or a fixed-pressure outlet for comparison (hazard 15), in
// outlet_boundary.h. The state that advances (and is checkpointed) is gas_state.h's.
//
// One step's right-hand side is a sequence of passes (computeRhs): the interior faces' fluxes and
// each cell's sum over them, the top layer's in-plane sums (the outlet's transverse terms), the
// inlet, the outlet, and the cell sources (pressure gradient, particles, gravity).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "simulate/fluid/gas_faces.h"
#include "simulate/fluid/gas_properties.h"
#include "simulate/fluid/gas_state.h"
#include "simulate/fluid/least_squares_stencils.h"
#include "simulate/fluid/outlet_boundary.h"

namespace fbmr {
class Scene;
}

namespace fbmr::fluid {

struct GasConfig {
  GasProperties gas;
  double gravity_m_s2 = 9.81;                 // along -z; 0 without [gravity]
  double timeStep_s = 1.25e-6;                // the gas step
  std::vector<double> inletInterstitial_m_s;  // per annulus, axial (docs/physics.md 8.2)
  double inletVoidage = 0.4;
  OutletKind outlet = OutletKind::characteristic;
  double outletPressure_pa = 1e5;     // p_infinity
  double outletRelaxation = 0.25;     // sigma of docs/physics.md 8.1
  double pressureDissipation = 0.1;   // xi of the mass-flux pressure dissipation (see above)
  double momentumDissipation = 0.05;  // xi_m of the momentum-flux dissipation (see above)

  // fluid.* keys (inlet velocities by annulus: inner annuli r < R - dr get fluid.inlet_velocity_inner_m_s,
  // the outer annulus fluid.inlet_velocity_outer_m_s, both scaled by fluid.superficial_velocity_m_s /
  // the mean superficial velocity they give, so the total matches the scene's superficial velocity).
  static GasConfig fromScene(const Scene& scene, const CylindricalGrid& grid, double gasTimeStep_s);
};

// What the gas did in the last step (for the progress line and the output file).
struct GasDiagnostics {
  double inletMassFlow_kg_s = 0.0, outletMassFlow_kg_s = 0.0;
  double gasMass_kg = 0.0;
  double massBalanceError = 0.0;    // (M - M_0 - integrated net inflow) / M_0
  double bottomPressure_pa = 0.0;   // area-mean pressure at the distributor face
  double topPressure_pa = 0.0;      // area-mean pressure at the outlet face
  double maxSpeed_m_s = 0.0;        // largest |u| in a cell
  std::size_t fastestCell = 0;      // the (first) cell with that |u|
  double maxAcousticCourant = 0.0;  // (|u| + c_T) dt / d_min
};

// The particles' force on the gas of each cell (N, sum_i w_ic F_d,i; the gas receives minus it,
// docs/physics.md 5.6; the -V grad p part is not included, model A), one value per cell; empty: none.
struct CellForce {
  std::span<const double> x_N, y_N, z_N;
  bool empty() const noexcept { return x_N.empty(); }
};

class GasSolver {
 public:
  // Starts at rest (u = 0) in hydrostatic equilibrium with the outlet pressure at the top
  // (p differs from uniform by rho g H = 1.3 Pa on the paper grid), voidage 1 everywhere.
  GasSolver(const CylindricalGrid& grid, GasConfig config);

  const GasFaces& faces() const noexcept { return faces_; }
  const GasConfig& config() const noexcept { return config_; }
  std::size_t cellCount() const noexcept { return state_.cellCount(); }

  // Sets the cell voidage (from the particles). alpha = eps rho is conserved, so the pressure
  // responds (p = c^2 alpha / eps): a particle entering a cell compresses its gas.
  void setVoidage(std::span<const double> voidage);
  // The same, but at constant pressure and velocity (alpha and m rescaled): for the first voidage,
  // so that particles present at t = 0 start in the hydrostatic rest state. Restarts the mass balance.
  void setVoidageAtConstantPressure(std::span<const double> voidage);
  // Overwrites the state (tests: uniform flow, pulses); keeps the voidage. Resets the AB3 history.
  // The outlet state takes the pressure extrapolated linearly to z = H from the top two cells and
  // the top cell's velocity.
  void setState(std::span<const double> pressure_pa, std::span<const double> ux, std::span<const double> uy,
                std::span<const double> uz);

  // One AB3 step of config.timeStep_s with the particles' force `particles` on the gas.
  void step(const CellForce& particles = {});
  // p, u and the pressure gradient of the current state and voidage (what step() computes first):
  // what the coupling reads before a step.
  void updatePrimitivesIfStale() {
    if (!primitivesCurrent_) updatePrimitives();
  }
  // Also the face-flux velocity (after setVoidage: what the particles read).
  void updateFields() {
    updatePrimitivesIfStale();
    reconstructVelocity();
  }
  // The gas velocity reconstructed from the face mass fluxes (m/s), per cell, as of the last
  // updateFields() (the least-squares fit of least_squares_stencils.h, exact for uniform flow in
  // every cell): what the particles' drag uses. On this collocated grid a bed whose voidage
  // varies from layer to layer drives an odd-even mode in the cell-centred m (the cell pressure
  // gradient cannot follow a drag that changes from cell to cell: on a layered lattice bed the
  // cell eps u alternates between layers while the face fluxes are the same in every layer). The
  // drag should see the flux that actually passes, so it uses the face fluxes.
  std::span<const double> reconstructedVelocityX() const noexcept { return recUx_; }
  std::span<const double> reconstructedVelocityY() const noexcept { return recUy_; }
  std::span<const double> reconstructedVelocityZ() const noexcept { return recUz_; }

  // Fields of the current state (flat cell order).
  double voidage(std::size_t c) const noexcept { return state_.eps[c]; }
  double density(std::size_t c) const noexcept { return state_.alpha[c] / state_.eps[c]; }
  double pressure(std::size_t c) const noexcept { return soundSpeed2_ * state_.alpha[c] / state_.eps[c]; }
  Vec3d velocity(std::size_t c) const noexcept {
    const double inv = 1.0 / state_.alpha[c];
    return {state_.mx[c] * inv, state_.my[c] * inv, state_.mz[c] * inv};
  }
  // Least-squares pressure gradient of the current state (Pa/m), per cell; also what the particles feel.
  std::span<const double> pressureGradientX() const noexcept { return gradX_; }
  std::span<const double> pressureGradientY() const noexcept { return gradY_; }
  std::span<const double> pressureGradientZ() const noexcept { return gradZ_; }
  std::span<const double> pressures() const noexcept { return p_; }
  std::span<const double> velocitiesX() const noexcept { return ux_; }
  std::span<const double> velocitiesY() const noexcept { return uy_; }
  std::span<const double> velocitiesZ() const noexcept { return uz_; }

  // The residual (time derivative per unit volume) of the current state without advancing it:
  // tests of geometric conservation and of the hydrostatic balance.
  struct Residual {
    std::vector<double> mass, momX, momY, momZ;
  };
  Residual residual();

  const GasDiagnostics& diagnostics() const noexcept { return diag_; }
  std::uint64_t steps() const noexcept { return state_.steps; }
  const GasState& state() const noexcept { return state_; }
  const OutletBoundary& outlet() const noexcept { return outlet_; }

  // Checkpoints: the state (gas_state.h) in `group`, the outlet's in its subgroup `outlet`.
  void save(hid_t group) const;
  // IoError naming the file and dataset if `group` does not hold a gas of this grid.
  void restore(hid_t group, const std::string& file);
  // Overwrites the state (tests: a broken state must stop the run); recomputes the primitives.
  void setGasState(const GasState& state);

 private:
  // The interior faces by shape, with only what the face loops read: in the layer plane
  // (S_z = d_z = n_z = 0) and between layers (S, d and n along z); the cylindrical grid has no
  // other shape (checked at construction). `face` is the index in GasFaces::interior (the order of
  // faceValues_ and of each cell's sums). 56-80 bytes a face instead of the 129 of InteriorFace
  // and its unit normal: the face loops read them from memory at every gas step, since the DEM
  // step in between evicts them from the caches.
  struct PlaneFace {
    std::uint32_t left, right, face;
    double areaX_m2, areaY_m2, area_m2, toRightX_m, toRightY_m, distance_m, normalX, normalY;
  };
  struct AxialFace {
    std::uint32_t left, right, face;
    double areaZ_m2, area_m2, toRightZ_m, distance_m, normalZ;
  };
  // One face's geometry in full (zeros where the shape has none), what the face kernels take.
  struct FaceGeometry {
    std::uint32_t left, right, face;
    Vec3d area_m2;
    double areaMagnitude_m2;
    Vec3d leftToRight_m;
    double distance_m;
    Vec3d normal;
    bool inPlane;
  };
  static FaceGeometry geometry(const PlaneFace& f) noexcept {
    return {f.left,       f.right,
            f.face,       {f.areaX_m2, f.areaY_m2, 0.0},
            f.area_m2,    {f.toRightX_m, f.toRightY_m, 0.0},
            f.distance_m, {f.normalX, f.normalY, 0.0},
            true};
  }
  static FaceGeometry geometry(const AxialFace& f) noexcept {
    return {f.left,       f.right,
            f.face,       {0.0, 0.0, f.areaZ_m2},
            f.area_m2,    {0.0, 0.0, f.toRightZ_m},
            f.distance_m, {0.0, 0.0, f.normalZ},
            false};
  }
  std::vector<PlaneFace> planeFaces_;
  std::vector<AxialFace> axialFaces_;
  // Runs kernel(FaceGeometry) over every interior face, in parallel on large grids.
  template <class Kernel>
  void forEachFace(const Kernel& kernel, bool parallel) const;
  // p, u, the least-squares gradients of p and m, and cellPack_, from alpha, m and eps.
  void updatePrimitives();
  // The right-hand side of the current state into state_.rates[0] and the outlet's, as passes:
  void computeRhs(const CellForce& particles);
  void interiorFluxPass();                      // each face's fluxes, then each cell's sum over its faces
  void topLayerPass();                          // the top layer's in-plane sums (the outlet's transverse terms)
  double inletPass();                           // kg/s in
  double outletPass();                          // kg/s out
  void sourcePass(const CellForce& particles);  // grad p, particles, gravity; per unit volume
  // Whether p, u and grad p (updatePrimitives) belong to the current state and voidage: the
  // coupling's updateFields and the step that follows it would otherwise compute them twice.
  bool primitivesCurrent_ = false;
  void reconstructVelocity();  // recU*_ from the face mass fluxes
  // kg/s, left -> right; L and R are the two cells' rows of cellPack_.
  double interiorMassFlux(const FaceGeometry& f, const double* L, const double* R) const noexcept;
  // Superficial mass flux rho_c eps_in u_in through a distributor face (kg m^-2 s^-1, docs/physics.md 8.2).
  double inletMassFlux(const BoundaryFace& f) const noexcept;
  double bottomFacePressure(const BoundaryFace& f) const noexcept;  // Pa, at z = 0
  // The momentum dissipation's face pressure (Pa, see above) from the two cells' rows.
  double momentumDissipationPressure(const FaceGeometry& f, const double* L, const double* R,
                                     double momentumDissipation_m_s) const noexcept;
  OutletCells outletCells() const noexcept;  // what the outlet reads of the cells
  void updateDiagnostics();
  void advance();  // the AB3 update of the cells, the outlet and the mass balance

  GasFaces faces_;
  // The interior faces of each cell, ascending, so that face loops can run in parallel in two
  // passes: the faces' values (face*_), then each cell's sum over its faces in face order, the
  // same order (and so the same bits) as one serial loop over the faces.
  std::vector<std::uint32_t> cellFaceOffset_, cellFace_;
  std::vector<double> cellSign_;                // per entry: +1 if the cell is the face's left cell, -1 if its right
                                                // (a multiply, not a branch: x + (-1) y is x - y exactly)
  std::vector<std::uint32_t> cellNeighbour_;    // per entry: the cell on the face's other side
  LeastSquaresStencils stencils_;               // per entry: gradient and face-flux coefficients
  std::vector<std::uint32_t> topInPlaneFaces_;  // interior faces with both cells in the top layer
  // Per interior face, c_faceValues interleaved values (the flux loop's mass and momentum fluxes;
  // the reconstruction's mass flux): one 32-byte row per face in the per-cell sums, not four arrays.
  static constexpr std::size_t c_faceValues = 4;
  std::vector<double> faceValues_;
  // (Worth a parallel region only on grids this large; the paper's has 2300 cells.)
  static constexpr std::size_t c_minParallelCells = 1024;
  GasConfig config_;
  double soundSpeed_, soundSpeed2_, cellVolume_;
  double pressureDissipationPerSpeed_;  // xi / c_T (s/m), once rather than per face
  GasState state_;
  // The primitives of state_ (updatePrimitives): p (Pa), u (m/s), the least-squares grad p (Pa/m).
  std::vector<double> p_, ux_, uy_, uz_, gradX_, gradY_, gradZ_;
  // What the face loops read of each cell, one row per cell (three cache lines for the two cells
  // of a face instead of one per field and cell): m, eps, p, u, grad p at the c_pack* offsets, and
  // the least-squares gradient of m, G_ab = dm_a / dx_b at c_packGradM + 3 a + b.
  static constexpr std::size_t c_packM = 0, c_packEps = 3, c_packP = 4, c_packU = 5, c_packGradP = 8, c_packGradM = 12,
                               c_packStride = 24;
  std::vector<double> cellPack_;
  std::vector<double> recUx_, recUy_, recUz_;
  OutletBoundary outlet_;
  double netInflow_ = 0.0;  // the last right-hand side's inflow - outflow (kg/s)
  GasDiagnostics diag_;
};

}  // namespace fbmr::fluid
