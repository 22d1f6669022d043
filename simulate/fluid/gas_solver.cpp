#include "simulate/fluid/gas_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/errors.h"

namespace fbmr::fluid {
namespace {

// AB3 with Euler and AB2 start-up (docs/physics.md 6.1): y += h (23 f0 - 16 f1 + 5 f2) / 12.
inline double ab3Increment(int depth, double h, double f0, double f1, double f2) noexcept {
  if (depth == 0) return h * f0;
  if (depth == 1) return h * (1.5 * f0 - 0.5 * f1);
  return h * (23.0 * f0 - 16.0 * f1 + 5.0 * f2) / 12.0;
}

}  // namespace

template <class Kernel>
void GasSolver::forEachFace(const Kernel& kernel, bool parallel) const {
#pragma omp parallel if (parallel)
  {
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < planeFaces_.size(); ++i) kernel(geometry(planeFaces_[i]));
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < axialFaces_.size(); ++i) kernel(geometry(axialFaces_[i]));
  }
}

GasSolver::GasSolver(const CylindricalGrid& grid, GasConfig config) : faces_(grid), config_(std::move(config)) {
  soundSpeed_ = config_.gas.isothermalSoundSpeed_m_s();
  soundSpeed2_ = soundSpeed_ * soundSpeed_;
  pressureDissipationPerSpeed_ = config_.pressureDissipation / soundSpeed_;
  cellVolume_ = grid.cellVolume_m3();
  if (static_cast<int>(config_.inletInterstitial_m_s.size()) != grid.annuli())
    throw std::invalid_argument("GasSolver: one inlet velocity per annulus is needed");
  const std::size_t n = grid.cellCount();
  for (auto* v : {&alpha_, &mx_, &my_, &mz_, &p_, &ux_, &uy_, &uz_, &gradX_, &gradY_, &gradZ_, &particleFx_,
                  &particleFy_, &particleFz_})
    v->assign(n, 0.0);
  eps_.assign(n, 1.0);
  const std::size_t nTop = faces_.top().size();
  for (auto* v : {&rhoB_, &uxB_, &uyB_, &wB_, &latMass_, &latMx_, &latMy_, &latMz_}) v->assign(nTop, 0.0);
  for (auto& h : rhs_)
    for (auto& f : h) f.assign(n, 0.0);
  cellPack_.assign(c_packStride * n, 0.0);
  for (auto* v : {&recUx_, &recUy_, &recUz_}) v->assign(n, 0.0);
  for (auto& h : outletRhs_)
    for (auto& f : h) f.assign(nTop, 0.0);
  const auto& interior = faces_.interior();
  cellFaceOffset_.assign(n + 1, 0);
  for (const InteriorFace& f : interior) ++cellFaceOffset_[f.left + 1], ++cellFaceOffset_[f.right + 1];
  for (std::size_t c = 0; c < n; ++c) cellFaceOffset_[c + 1] += cellFaceOffset_[c];
  cellFace_.resize(cellFaceOffset_[n]);
  cellSign_.resize(cellFaceOffset_[n]);
  cellNeighbour_.resize(cellFaceOffset_[n]);
  {
    std::vector<std::uint32_t> fill(cellFaceOffset_.begin(), cellFaceOffset_.end() - 1);
    for (std::uint32_t k = 0; k < interior.size(); ++k) {
      const InteriorFace& f = interior[k];
      cellFace_[fill[f.left]] = k, cellSign_[fill[f.left]] = 1.0, cellNeighbour_[fill[f.left]++] = f.right;
      cellFace_[fill[f.right]] = k, cellSign_[fill[f.right]] = -1.0, cellNeighbour_[fill[f.right]++] = f.left;
    }
  }
  if (grid.layers() < 2)
    throw InputError("fluid.layers = " + std::to_string(grid.layers()) +
                     ": the gas solver needs at least 2 layers (its least-squares gradients need an axial neighbour)");
  stencils_ = buildLeastSquaresStencils(faces_, cellFaceOffset_, cellFace_);
  const std::size_t topLayerStart = grid.cellsPerLayer() * (grid.layers() - 1);
  for (std::uint32_t k = 0; k < interior.size(); ++k)
    if (interior[k].left >= topLayerStart && interior[k].right >= topLayerStart) topInPlaneFaces_.push_back(k);
  faceValues_.assign(c_faceValues * interior.size(), 0.0);
  // The faces by shape (see PlaneFace, AxialFace), with their unit normals S / |S|. The momentum
  // dissipation then needs only G_xx, G_xy, G_yx, G_yy (in-plane faces) and G_zz (axial faces).
  for (std::uint32_t k = 0; k < interior.size(); ++k) {
    const InteriorFace& f = interior[k];
    const double invA = 1.0 / f.areaMagnitude_m2;
    const Vec3d &S = f.area_m2, &d = f.leftToRight_m;
    if (S.z == 0.0 && d.z == 0.0)
      planeFaces_.push_back({f.left, f.right, k, S.x, S.y, f.areaMagnitude_m2, d.x, d.y, f.distance_m, S.x * invA,
                             S.y * invA});
    else if (S.x == 0.0 && S.y == 0.0 && d.x == 0.0 && d.y == 0.0)
      axialFaces_.push_back({f.left, f.right, k, S.z, f.areaMagnitude_m2, d.z, f.distance_m, S.z * invA});
    else
      throw std::logic_error("GasSolver: interior face " + std::to_string(k) +
                             " is neither in a layer plane nor between layers");
  }

  // Hydrostatic rest state: dp/dz = -rho g = -p g / c^2, p(H) = p_infinity, so
  // p(z) = p_inf exp(g (H - z) / c^2) (isothermal atmosphere).
  const double height = grid.height_m(), g = config_.gravity_m_s2;
  std::vector<double> pressure(n), zero(n, 0.0);
  for (std::size_t c = 0; c < n; ++c)
    pressure[c] = config_.outletPressure_pa * std::exp(g * (height - faces_.centroids()[c].z) / soundSpeed2_);
  setState(pressure, zero, zero, zero);
  for (std::size_t f = 0; f < nTop; ++f) rhoB_[f] = config_.outletPressure_pa / soundSpeed2_;
  updatePrimitives();
}

void GasSolver::setVoidage(std::span<const double> voidage) {
  std::copy(voidage.begin(), voidage.end(), eps_.begin());
  primitivesCurrent_ = false;
}

void GasSolver::setVoidageAtConstantPressure(std::span<const double> voidage) {
  updatePrimitives();
  const std::vector<double> p = p_, ux = ux_, uy = uy_, uz = uz_;
  setVoidage(voidage);
  setState(p, ux, uy, uz);  // also restarts the AB3 history: meant for t = 0
}

void GasSolver::setParticleForce(std::span<const double> fx, std::span<const double> fy, std::span<const double> fz) {
  std::copy(fx.begin(), fx.end(), particleFx_.begin());
  std::copy(fy.begin(), fy.end(), particleFy_.begin());
  std::copy(fz.begin(), fz.end(), particleFz_.begin());
}

void GasSolver::startDragResponse(std::span<const double> factor_kg_s) {
  if (!primitivesCurrent_) updatePrimitives();  // u_c,0: the velocity of this state
  const std::size_t n = alpha_.size();
  if (responseFactor_.empty()) {
    responseFactor_.assign(n, 0.0);
    for (int q = 0; q < 3; ++q) responseVelocity_[q].assign(n, 0.0), responseImpulse_[q].assign(n, 0.0);
  }
  const std::vector<double>* u[3] = {&ux_, &uy_, &uz_};
  for (std::size_t c = 0; c < n; ++c) {
    const double k = factor_kg_s[c];
    responseFactor_[c] = k;
    for (int q = 0; q < 3; ++q) {
      responseVelocity_[q][c] = (*u[q])[c];
      if (k > 0.0) responseImpulse_[q][c] = 0.0;
    }
  }
}

void GasSolver::setState(std::span<const double> pressure, std::span<const double> ux, std::span<const double> uy,
                         std::span<const double> uz) {
  primitivesCurrent_ = false;
  for (std::size_t c = 0; c < alpha_.size(); ++c) {
    alpha_[c] = eps_[c] * pressure[c] / soundSpeed2_;
    mx_[c] = alpha_[c] * ux[c];
    my_[c] = alpha_[c] * uy[c];
    mz_[c] = alpha_[c] * uz[c];
  }
  const auto& top = faces_.top();
  const std::size_t perLayer = faces_.grid().cellsPerLayer();
  for (std::size_t f = 0; f < top.size(); ++f) {
    const std::size_t c = top[f].cell;
    rhoB_[f] = (1.5 * pressure[c] - 0.5 * pressure[c - perLayer]) / soundSpeed2_;  // p at z = H, linearly
    uxB_[f] = ux[c];
    uyB_[f] = uy[c];
    wB_[f] = uz[c];
  }
  historyDepth_ = 0;
  initialMass_ = 0.0;
  for (double a : alpha_) initialMass_ += a * cellVolume_;
  integratedInflow_ = 0.0;
  updatePrimitives();
  // Diagnostics of this state (flows, pressures), so that a frame written before the first step
  // reports the inlet flow that is about to enter rather than zeros.
  computeRhs();
  updateDiagnostics();
  diag_.gasMass_kg = initialMass_;
  diag_.massBalanceError = 0.0;
}

void GasSolver::updatePrimitives() {
  primitivesCurrent_ = true;
  const std::size_t n = alpha_.size();
  const bool parallel = n >= c_minParallelCells;
  double* pack = cellPack_.data();
  // p and u, and each cell's row of cellPack_ (the gradients are added to it below).
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t c = 0; c < n; ++c) {
    p_[c] = soundSpeed2_ * alpha_[c] / eps_[c];
    const double inv = 1.0 / alpha_[c];
    ux_[c] = mx_[c] * inv;
    uy_[c] = my_[c] * inv;
    uz_[c] = mz_[c] * inv;
    double* r = pack + c_packStride * c;
    r[c_packM] = mx_[c], r[c_packM + 1] = my_[c], r[c_packM + 2] = mz_[c];
    r[c_packEps] = eps_[c], r[c_packP] = p_[c];
    r[c_packU] = ux_[c], r[c_packU + 1] = uy_[c], r[c_packU + 2] = uz_[c];
  }
  const auto& top = faces_.top();
  if (config_.outlet == OutletKind::fixedPressure)
    for (std::size_t f = 0; f < top.size(); ++f) {
      const std::size_t c = top[f].cell;
      rhoB_[f] = config_.outletPressure_pa / soundSpeed2_;
      uxB_[f] = ux_[c];
      uyB_[f] = uy_[c];
      wB_[f] = uz_[c];
    }
  // The least-squares gradients (least_squares_stencils.h), both in one cell loop:
  //   (grad p)_c = sum_e a_e (p_nb - p_c),  G_ab = dm_a/dx_b = sum_e (a_e)_b (m_a,nb - m_a,c),
  // each entry's neighbour read from its row (G only where the momentum dissipation reads it, see
  // PlaneFace, AxialFace). Each cell's sum runs over its entries in order: the bits of a serial loop.
  const Vec3d* weight = stencils_.gradient.data();
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t c = 0; c < n; ++c) {
    double gx = 0.0, gy = 0.0, gz = 0.0;
    double G[9] = {};
    double* C = pack + c_packStride * c;
    for (std::uint32_t e = cellFaceOffset_[c]; e < cellFaceOffset_[c + 1]; ++e) {
      const double* N = pack + c_packStride * cellNeighbour_[e];
      const Vec3d& a = weight[e];
      const double dp = N[c_packP] - C[c_packP];
      gx += a.x * dp, gy += a.y * dp, gz += a.z * dp;
      const double dm[3] = {N[c_packM] - C[c_packM], N[c_packM + 1] - C[c_packM + 1], N[c_packM + 2] - C[c_packM + 2]};
      G[0] += dm[0] * a.x, G[1] += dm[0] * a.y;
      G[3] += dm[1] * a.x, G[4] += dm[1] * a.y;
      G[8] += dm[2] * a.z;
    }
    gradX_[c] = gx, gradY_[c] = gy, gradZ_[c] = gz;
    C[c_packGradP] = gx, C[c_packGradP + 1] = gy, C[c_packGradP + 2] = gz;
    for (int q = 0; q < 9; ++q) C[c_packGradM + q] = G[q];
  }
  // The outlet face of each top cell, with the outlet state p_b and m_b = eps_c rho_b u_b (serial:
  // one face per cell, a fixed order).
  for (std::size_t t = 0; t < top.size(); ++t) {
    const std::size_t c = top[t].cell;
    const Vec3d& a = stencils_.topGradient[t];
    double* C = pack + c_packStride * c;
    const double dp = soundSpeed2_ * rhoB_[t] - C[c_packP];
    gradX_[c] += a.x * dp, gradY_[c] += a.y * dp, gradZ_[c] += a.z * dp;
    C[c_packGradP] = gradX_[c], C[c_packGradP + 1] = gradY_[c], C[c_packGradP + 2] = gradZ_[c];
    const double mB = eps_[c] * rhoB_[t];
    const double dm[3] = {mB * uxB_[t] - C[c_packM], mB * uyB_[t] - C[c_packM + 1], mB * wB_[t] - C[c_packM + 2]};
    double* G = C + c_packGradM;
    G[0] += dm[0] * a.x, G[1] += dm[0] * a.y;
    G[3] += dm[1] * a.x, G[4] += dm[1] * a.y;
    G[8] += dm[2] * a.z;
  }
}

double GasSolver::inletMassFlux(const BoundaryFace& f) const noexcept {
  const double uIn = config_.inletInterstitial_m_s[faces_.annulusOfCell(f.cell)];
  return (alpha_[f.cell] / eps_[f.cell]) * config_.inletVoidage * uIn;
}

double GasSolver::bottomFacePressure(const BoundaryFace& f) const noexcept {
  // Linear extrapolation to z = 0 from the two bottom cells, so the bottom cell's gradient is
  // the full one, not half (a zero-gradient face would halve it).
  if (faces_.grid().layers() == 1) return p_[f.cell];
  return 1.5 * p_[f.cell] - 0.5 * p_[f.cell + faces_.grid().cellsPerLayer()];
}

inline double GasSolver::interiorMassFlux(const FaceGeometry& f, const double* L, const double* R) const noexcept {
  const Vec3d& S = f.area_m2;
  const double* mL = L + c_packM;
  const double* mR = R + c_packM;
  const double central = 0.5 * ((mL[0] + mR[0]) * S.x + (mL[1] + mR[1]) * S.y + (mL[2] + mR[2]) * S.z);
  const double epsF = 0.5 * (L[c_packEps] + R[c_packEps]);
  const Vec3d& d = f.leftToRight_m;
  const double* gL = L + c_packGradP;
  const double* gR = R + c_packGradP;
  const double thirdDifference =
      (R[c_packP] - L[c_packP]) - 0.5 * ((gL[0] + gR[0]) * d.x + (gL[1] + gR[1]) * d.y + (gL[2] + gR[2]) * d.z);
  return central - pressureDissipationPerSpeed_ * epsF * f.areaMagnitude_m2 * thirdDifference;
}

void GasSolver::reconstructVelocity() {
  // m_rec,c = sum_f b_f mdot_f,out over the faces that carry a flux (least_squares_stencils.h):
  // exact for a uniform m, and the mean of the face fluxes in a steady flow, where the
  // cell-centred m may carry an odd-even mode.
  const std::size_t n = recUx_.size();
  const bool parallel = n >= c_minParallelCells;
  const double* pack = cellPack_.data();  // (filled by updatePrimitives for this state)
  forEachFace(
      [&](const FaceGeometry& f) {
        faceValues_[c_faceValues * f.face] = interiorMassFlux(f, pack + c_packStride * f.left, pack + c_packStride * f.right);
      },
      parallel);
  const Vec3d* weight = stencils_.flux.data();
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t c = 0; c < n; ++c) {
    double x = 0.0, y = 0.0, z = 0.0;
    for (std::uint32_t e = cellFaceOffset_[c]; e < cellFaceOffset_[c + 1]; ++e) {
      const double mdotOut = cellSign_[e] * faceValues_[c_faceValues * cellFace_[e]];
      x += mdotOut * weight[e].x, y += mdotOut * weight[e].y, z += mdotOut * weight[e].z;
    }
    recUx_[c] = x, recUy_[c] = y, recUz_[c] = z;
  }
  auto add = [&](std::size_t c, double mdotOut, const Vec3d& b) {
    recUx_[c] += mdotOut * b.x, recUy_[c] += mdotOut * b.y, recUz_[c] += mdotOut * b.z;
  };
  const auto& bottom = faces_.bottom();
  for (std::size_t f = 0; f < bottom.size(); ++f)
    add(bottom[f].cell, -inletMassFlux(bottom[f]) * bottom[f].areaMagnitude_m2, stencils_.bottomFlux[f]);
  const auto& top = faces_.top();
  for (std::size_t t = 0; t < top.size(); ++t) {
    const std::size_t c = top[t].cell;
    add(c, eps_[c] * rhoB_[t] * wB_[t] * top[t].areaMagnitude_m2, stencils_.topFlux[t]);
  }
  for (std::size_t c = 0; c < n; ++c) {
    const double inv = 1.0 / alpha_[c];
    recUx_[c] *= inv;
    recUy_[c] *= inv;
    recUz_[c] *= inv;
  }
}

void GasSolver::computeRhs() {  // (updatePrimitives has filled cellPack_ for this state)
  auto& [mass, momX, momY, momZ] = rhs_[0];
  std::fill(latMass_.begin(), latMass_.end(), 0.0);
  std::fill(latMx_.begin(), latMx_.end(), 0.0);
  std::fill(latMy_.begin(), latMy_.end(), 0.0);
  std::fill(latMz_.begin(), latMz_.end(), 0.0);
  const CylindricalGrid& grid = faces_.grid();
  const std::size_t perLayer = grid.cellsPerLayer();
  const std::size_t topLayerStart = perLayer * (grid.layers() - 1);
  const double mu = config_.gas.viscosity_pa_s;
  const double momentumDissipation = 0.5 * config_.momentumDissipation * soundSpeed_;  // m/s

  // Interior faces: each face's mass and momentum fluxes (in parallel), then each cell's sum
  // over its faces in face order, then the top layer's in-plane sums (serial, face order).
  const auto& interior = faces_.interior();
  const std::size_t n = mass.size();
  const bool parallel = n >= c_minParallelCells;
  forEachFace([&](const FaceGeometry& f) {
    const double* L = cellPack_.data() + c_packStride * f.left;
    const double* R = cellPack_.data() + c_packStride * f.right;
    const Vec3d& S = f.area_m2;
    const double epsF = 0.5 * (L[c_packEps] + R[c_packEps]);
    const Vec3d& d = f.leftToRight_m;
    const double mdot = interiorMassFlux(f, L, R);  // kg/s, L -> R
    // Momentum dissipation: a face pressure -xi_m c_T / 2 times the third difference of the normal
    // mass flux m . n, which damps the odd-even mode of m that the central mass flux cannot see.
    const double nx = f.normal.x, ny = f.normal.y, nz = f.normal.z;
    double averagedSlope = 0.0;  // n . ((G_L + G_R) / 2) d = sum_ab n_a (G_L + G_R)_ab / 2 d_b
    {
      const double* GL = L + c_packGradM;
      const double* GR = R + c_packGradM;
      auto term = [&](double na, int a, int b, double db) { return na * 0.5 * (GL[3 * a + b] + GR[3 * a + b]) * db; };
      // The terms that are not zero, in the order of the full sum (the same bits as that sum).
      if (f.inPlane)
        averagedSlope = ((term(nx, 0, 0, d.x) + term(nx, 0, 1, d.y)) + term(ny, 1, 0, d.x)) + term(ny, 1, 1, d.y);
      else
        averagedSlope = term(nz, 2, 2, d.z);
    }
    const double* mL = L + c_packM;
    const double* mR = R + c_packM;
    const double fluxThirdDifference =
        nx * (mR[0] - mL[0]) + ny * (mR[1] - mL[1]) + nz * (mR[2] - mL[2]) - averagedSlope;
    const double dissipativePressure = -momentumDissipation * fluxThirdDifference;  // Pa
    const double pressureFlux = epsF * dissipativePressure;                        // times S: N
    const double* uL = L + c_packU;
    const double* uR = R + c_packU;
    // The upwind velocity as selects of values already loaded (not a load from a selected row,
    // which waits for mdot).
    const bool fromLeft = mdot >= 0.0;
    const double upX = fromLeft ? uL[0] : uR[0], upY = fromLeft ? uL[1] : uR[1], upZ = fromLeft ? uL[2] : uR[2];
    const double viscous = mu * epsF * f.areaMagnitude_m2 / f.distance_m;  // kg/s: times (u_R - u_L)
    double* v = faceValues_.data() + c_faceValues * f.face;
    v[0] = mdot;
    v[1] = mdot * upX - viscous * (uR[0] - uL[0]) + pressureFlux * S.x;
    v[2] = mdot * upY - viscous * (uR[1] - uL[1]) + pressureFlux * S.y;
    v[3] = mdot * upZ - viscous * (uR[2] - uL[2]) + pressureFlux * S.z;
  }, parallel);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t c = 0; c < n; ++c) {
    double dm = 0.0, fx = 0.0, fy = 0.0, fz = 0.0;
    for (std::uint32_t e = cellFaceOffset_[c]; e < cellFaceOffset_[c + 1]; ++e) {
      const double* v = faceValues_.data() + c_faceValues * cellFace_[e];
      const double sign = cellSign_[e];  // out of the left cell, into the right one
      dm -= sign * v[0], fx -= sign * v[1], fy -= sign * v[2], fz -= sign * v[3];
    }
    mass[c] = dm, momX[c] = fx, momY[c] = fy, momZ[c] = fz;
  }
  for (const std::uint32_t k : topInPlaneFaces_) {  // the in-plane faces of the top layer
    const InteriorFace& f = interior[k];
    const std::size_t L = f.left, R = f.right, a = L - topLayerStart, b = R - topLayerStart;
    const double* v = faceValues_.data() + c_faceValues * k;
    const double mdot = v[0], fx = v[1], fy = v[2], fz = v[3];
    latMass_[a] -= mdot;
    latMass_[b] += mdot;
    latMx_[a] -= fx;
    latMy_[a] -= fy;
    latMz_[a] -= fz;
    latMx_[b] += fx;
    latMy_[b] += fy;
    latMz_[b] += fz;
  }

  // Inlet: superficial mass flux rho_c eps_in u_in through each distributor face (docs/physics.md 8.2;
  // eps_in at the face, not the first cell's eps, hazard 21), axial momentum mdot u_in.
  double inflow = 0.0, outflow = 0.0;
  for (const BoundaryFace& f : faces_.bottom()) {
    const double uIn = config_.inletInterstitial_m_s[faces_.annulusOfCell(f.cell)];
    const double mdot = inletMassFlux(f) * f.areaMagnitude_m2;
    mass[f.cell] += mdot;
    momZ[f.cell] += mdot * uIn;
    inflow += mdot;
  }
  // Outlet: fluxes from the boundary state (docs/physics.md 8.1).
  const auto& top = faces_.top();
  for (std::size_t t = 0; t < top.size(); ++t) {
    const std::size_t c = top[t].cell;
    const double mdot = eps_[c] * rhoB_[t] * wB_[t] * top[t].areaMagnitude_m2;
    mass[c] -= mdot;
    momX[c] -= mdot * uxB_[t];
    momY[c] -= mdot * uyB_[t];
    momZ[c] -= mdot * wB_[t];
    outflow += mdot;
  }
  // Cell sources: -eps V grad p (model A), -F_particles (drag reaction, with its linear response
  // if set), alpha g V along -z.
  const double invV = 1.0 / cellVolume_, g = config_.gravity_m_s2;
  const bool respond = !responseFactor_.empty();
  const auto &[u0x, u0y, u0z] = responseVelocity_;
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t c = 0; c < n; ++c) {
    double fx = particleFx_[c], fy = particleFy_[c], fz = particleFz_[c];
    if (respond) {  // (the same for every cell: the compiler hoists it)
      const double k = responseFactor_[c];
      fx += k * (ux_[c] - u0x[c]), fy += k * (uy_[c] - u0y[c]), fz += k * (uz_[c] - u0z[c]);
    }
    momX[c] = (momX[c] - fx) * invV - eps_[c] * gradX_[c];
    momY[c] = (momY[c] - fy) * invV - eps_[c] * gradY_[c];
    momZ[c] = (momZ[c] - fz) * invV - eps_[c] * gradZ_[c] - alpha_[c] * g;
    mass[c] *= invV;
  }
  for (std::size_t t = 0; t < latMass_.size(); ++t) {
    const std::size_t c = topLayerStart + t;
    latMass_[t] *= invV;
    // (The in-plane pressure gradient is the in-layer part of the least squares: the axial
    // neighbours' offsets have no x, y component, so they do not enter grad_x p, grad_y p.)
    latMx_[t] = latMx_[t] * invV - eps_[c] * gradX_[c];
    latMy_[t] = latMy_[t] * invV - eps_[c] * gradY_[c];
    latMz_[t] *= invV;
  }
  netInflow_ = inflow - outflow;
  diag_.inletMassFlow_kg_s = inflow;
  diag_.outletMassFlow_kg_s = outflow;
}

void GasSolver::computeOutletRhs() {
  auto& [dRho, dUx, dUy, dW] = outletRhs_[0];
  const auto& top = faces_.top();
  if (config_.outlet == OutletKind::fixedPressure) {
    for (auto* v : {&dRho, &dUx, &dUy, &dW}) std::fill(v->begin(), v->end(), 0.0);
    return;
  }
  const double c = soundSpeed_, c2 = soundSpeed2_, g = config_.gravity_m_s2;
  const double lRef = faces_.grid().height_m();
  for (std::size_t t = 0; t < top.size(); ++t) {
    const std::size_t cell = top[t].cell;
    const double h = top[t].halfThickness_m;
    const double rho = rhoB_[t], w = wB_[t], pb = c2 * rho;
    // One-sided derivatives from the interior (docs/physics.md 8.1).
    const double dpdz = (pb - p_[cell]) / h, dwdz = (w - uz_[cell]) / h;
    const double lPlus = (w + c) * (dpdz + rho * c * dwdz);  // outgoing acoustic wave
    const double mach = w / c;
    const double k = config_.outletRelaxation * (1.0 - mach * mach) * c / lRef;
    // Incoming wave: linear relaxation to p_inf, plus rho c g so that the hydrostatic state with
    // p_b = p_inf is steady (without it the outlet settles rho c g / K = 5 Pa above p_inf).
    const double lMinus = k * (pb - config_.outletPressure_pa) + rho * c * g;
    // Transverse terms: the in-plane parts of the top cell's balance, as primitive rates.
    const double alpha = alpha_[cell];
    const double dRhoT = latMass_[t] / eps_[cell];
    const double dUxT = (latMx_[t] - ux_[cell] * latMass_[t]) / alpha;
    const double dUyT = (latMy_[t] - uy_[cell] * latMass_[t]) / alpha;
    const double dWT = (latMz_[t] - uz_[cell] * latMass_[t]) / alpha;
    dRho[t] = -(lPlus + lMinus) / (2.0 * c2) + dRhoT;
    dW[t] = -(lPlus - lMinus) / (2.0 * rho * c) + dWT - g;
    // Tangential velocity: carried out of the domain where w > 0; relaxed to 0 on back-flow.
    const double lx = w > 0.0 ? w * (uxB_[t] - ux_[cell]) / h : k * uxB_[t];
    const double ly = w > 0.0 ? w * (uyB_[t] - uy_[cell]) / h : k * uyB_[t];
    dUx[t] = -lx + dUxT;
    dUy[t] = -ly + dUyT;
  }
}

void GasSolver::updateDiagnostics() {
  const auto& bottom = faces_.bottom();
  const auto& top = faces_.top();
  double pBottom = 0.0, pTop = 0.0;
  for (const BoundaryFace& f : bottom) pBottom += bottomFacePressure(f);
  for (std::size_t t = 0; t < top.size(); ++t) pTop += soundSpeed2_ * rhoB_[t];
  diag_.bottomPressure_pa = pBottom / static_cast<double>(bottom.size());
  diag_.topPressure_pa = pTop / static_cast<double>(top.size());
  double maxSpeed2 = 0.0;
  std::size_t fastest = 0;
  for (std::size_t c = 0; c < alpha_.size(); ++c) {
    const double speed2 = ux_[c] * ux_[c] + uy_[c] * uy_[c] + uz_[c] * uz_[c];
    // (A NaN speed is the fastest: the guard then names where the state broke.)
    if (speed2 > maxSpeed2 || (std::isnan(speed2) && !std::isnan(maxSpeed2))) maxSpeed2 = speed2, fastest = c;
  }
  diag_.maxSpeed_m_s = std::sqrt(maxSpeed2);
  diag_.fastestCell = fastest;
  diag_.maxAcousticCourant = (diag_.maxSpeed_m_s + soundSpeed_) * config_.timeStep_s / faces_.shortestDistance_m();
}

GasSolver::Residual GasSolver::residual() {
  updatePrimitives();
  computeRhs();
  computeOutletRhs();
  return {rhs_[0][0], rhs_[0][1], rhs_[0][2], rhs_[0][3]};
}

void GasSolver::step() {
  if (!primitivesCurrent_) updatePrimitives();
  computeRhs();
  computeOutletRhs();
  updateDiagnostics();
  const double h = config_.timeStep_s;
  // The response's part of this step's source: the impulse h K_c (u_c - u_c,0) it adds (the AB3
  // weights of each source value sum to 1, so over the run this is what the gas receives).
  if (!responseFactor_.empty()) {
    const std::vector<double>* u[3] = {&ux_, &uy_, &uz_};
    for (int q = 0; q < 3; ++q)
      for (std::size_t c = 0; c < responseFactor_.size(); ++c)
        responseImpulse_[q][c] += h * responseFactor_[c] * ((*u[q])[c] - responseVelocity_[q][c]);
  }
  const int depth = std::min(historyDepth_, 2);
  std::array<double*, c_fields> y{alpha_.data(), mx_.data(), my_.data(), mz_.data()};
  std::array<const double*, c_fields> f0, f1, f2;
  for (int q = 0; q < c_fields; ++q) f0[q] = rhs_[0][q].data(), f1[q] = rhs_[1][q].data(), f2[q] = rhs_[2][q].data();
  const std::size_t n = alpha_.size();
#pragma omp parallel for schedule(static) if (n >= c_minParallelCells)
  for (std::size_t c = 0; c < n; ++c)
    for (int q = 0; q < c_fields; ++q) y[q][c] += ab3Increment(depth, h, f0[q][c], f1[q][c], f2[q][c]);
  if (config_.outlet == OutletKind::characteristic) {
    std::array<std::vector<double>*, c_outletFields> outlet{&rhoB_, &uxB_, &uyB_, &wB_};
    for (int q = 0; q < c_outletFields; ++q) {
      std::vector<double>& y = *outlet[q];
      const auto& f0 = outletRhs_[0][q];
      const auto& f1 = outletRhs_[1][q];
      const auto& f2 = outletRhs_[2][q];
      for (std::size_t t = 0; t < y.size(); ++t) y[t] += ab3Increment(depth, h, f0[t], f1[t], f2[t]);
    }
  }
  netInflowHistory_[2] = netInflowHistory_[1];
  netInflowHistory_[1] = netInflowHistory_[0];
  netInflowHistory_[0] = netInflow_;
  integratedInflow_ += ab3Increment(depth, h, netInflowHistory_[0], netInflowHistory_[1], netInflowHistory_[2]);
  std::swap(rhs_[2], rhs_[1]);
  std::swap(rhs_[1], rhs_[0]);
  std::swap(outletRhs_[2], outletRhs_[1]);
  std::swap(outletRhs_[1], outletRhs_[0]);
  historyDepth_ = std::min(historyDepth_ + 1, 2);
  primitivesCurrent_ = false;  // (the state has moved on)
  ++steps_;
  double massNow = 0.0;
  for (double a : alpha_) massNow += a * cellVolume_;
  diag_.gasMass_kg = massNow;
  diag_.massBalanceError = (massNow - initialMass_ - integratedInflow_) / initialMass_;
  if (!std::isfinite(massNow))
    throw InstabilityError("gas step " + std::to_string(steps_) + ": the gas state is not finite (its mass is " +
                           std::to_string(massNow) + " kg): the gas solver blew up; use a smaller gas step "
                           "(fluid.steps_per_particle_step, integration.time_step_s)");
}

std::vector<double> GasSolver::saveState() const {
  std::vector<double> out;
  auto append = [&](const std::vector<double>& v) { out.insert(out.end(), v.begin(), v.end()); };
  for (const auto* v : {&alpha_, &mx_, &my_, &mz_, &eps_, &rhoB_, &uxB_, &uyB_, &wB_}) append(*v);
  for (int h = 1; h <= 2; ++h) {
    for (const auto& f : rhs_[h]) append(f);
    for (const auto& f : outletRhs_[h]) append(f);
  }
  out.push_back(static_cast<double>(historyDepth_));
  out.push_back(static_cast<double>(steps_));
  out.push_back(netInflowHistory_[0]);
  out.push_back(netInflowHistory_[1]);
  out.push_back(netInflowHistory_[2]);
  out.push_back(initialMass_);
  out.push_back(integratedInflow_);
  // The drag response (startDragResponse): a flag, then K_c, u_c,0 and the impulse (zeros if none).
  out.push_back(responseFactor_.empty() ? 0.0 : 1.0);
  const std::size_t n = alpha_.size();
  if (responseFactor_.empty()) {
    out.insert(out.end(), 7 * n, 0.0);
  } else {
    append(responseFactor_);
    for (const auto& v : responseVelocity_) append(v);
    for (const auto& v : responseImpulse_) append(v);
  }
  return out;
}

void GasSolver::restoreState(std::span<const double> saved) {
  std::size_t pos = 0;
  const std::size_t n = alpha_.size(), nTop = rhoB_.size();
  const std::size_t expected = 5 * n + 4 * nTop + 2 * (c_fields * n + c_outletFields * nTop) + 7 + 1 + 7 * n;
  if (saved.size() != expected)
    throw std::invalid_argument("gas state has " + std::to_string(saved.size()) + " values, expected " +
                                std::to_string(expected) + " for this grid");
  auto take = [&](std::vector<double>& v) {
    std::copy(saved.begin() + static_cast<std::ptrdiff_t>(pos), saved.begin() + static_cast<std::ptrdiff_t>(pos + v.size()),
              v.begin());
    pos += v.size();
  };
  for (auto* v : {&alpha_, &mx_, &my_, &mz_, &eps_, &rhoB_, &uxB_, &uyB_, &wB_}) take(*v);
  for (int h = 1; h <= 2; ++h) {
    for (auto& f : rhs_[h]) take(f);
    for (auto& f : outletRhs_[h]) take(f);
  }
  historyDepth_ = static_cast<int>(saved[pos++]);
  steps_ = static_cast<std::uint64_t>(saved[pos++]);
  netInflowHistory_[0] = saved[pos++];
  netInflowHistory_[1] = saved[pos++];
  netInflowHistory_[2] = saved[pos++];
  initialMass_ = saved[pos++];
  integratedInflow_ = saved[pos++];
  if (saved[pos++] != 0.0) {
    responseFactor_.resize(n);
    take(responseFactor_);
    for (auto& v : responseVelocity_) v.resize(n), take(v);
    for (auto& v : responseImpulse_) v.resize(n), take(v);
  } else {
    responseFactor_.clear();
  }
  updatePrimitives();
}

}  // namespace fbmr::fluid
