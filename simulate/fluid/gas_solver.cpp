#include "simulate/fluid/gas_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/errors.h"

namespace fbmr::fluid {
namespace {

OutletSettings outletSettings(const GasConfig& config, const CylindricalGrid& grid) {
  return {config.outlet,       config.outletPressure_pa, config.outletRelaxation, config.gas.isothermalSoundSpeed_m_s(),
          config.gravity_m_s2, grid.height_m()};
}

}  // namespace

GasSolver::GasSolver(const CylindricalGrid& grid, GasConfig config)
    : faces_(grid), config_(std::move(config)), outlet_(faces_, outletSettings(config_, grid)) {
  soundSpeed_ = config_.gas.isothermalSoundSpeed_m_s();
  soundSpeed2_ = soundSpeed_ * soundSpeed_;
  pressureDissipationPerSpeed_ = config_.pressureDissipation / soundSpeed_;
  cellVolume_ = grid.cellVolume_m3();
  if (static_cast<int>(config_.inletInterstitial_m_s.size()) != grid.annuli())
    throw std::invalid_argument("GasSolver: one inlet velocity per annulus is needed");
  const std::size_t n = grid.cellCount();
  state_.resize(n);
  for (auto* v : {&p_, &ux_, &uy_, &uz_, &gradX_, &gradY_, &gradZ_, &recUx_, &recUy_, &recUz_}) v->assign(n, 0.0);
  cellPack_.assign(c_packStride * n, 0.0);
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
      planeFaces_.push_back(
          {f.left, f.right, k, S.x, S.y, f.areaMagnitude_m2, d.x, d.y, f.distance_m, S.x * invA, S.y * invA});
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
  outlet_.toOutletPressure();
  updatePrimitives();
}

void GasSolver::setVoidage(std::span<const double> voidage) {
  std::copy(voidage.begin(), voidage.end(), state_.eps.begin());
  primitivesCurrent_ = false;
}

void GasSolver::setVoidageAtConstantPressure(std::span<const double> voidage) {
  updatePrimitives();
  const std::vector<double> p = p_, ux = ux_, uy = uy_, uz = uz_;
  setVoidage(voidage);
  setState(p, ux, uy, uz);  // also restarts the AB3 history: meant for t = 0
}

void GasSolver::setState(std::span<const double> pressure, std::span<const double> ux, std::span<const double> uy,
                         std::span<const double> uz) {
  primitivesCurrent_ = false;
  for (std::size_t c = 0; c < state_.alpha.size(); ++c) {
    state_.alpha[c] = state_.eps[c] * pressure[c] / soundSpeed2_;
    state_.mx[c] = state_.alpha[c] * ux[c];
    state_.my[c] = state_.alpha[c] * uy[c];
    state_.mz[c] = state_.alpha[c] * uz[c];
  }
  outlet_.setFromCells(pressure, ux, uy, uz);
  state_.historyDepth = 0;
  state_.initialMass_kg = 0.0;
  for (double a : state_.alpha) state_.initialMass_kg += a * cellVolume_;
  state_.integratedInflow_kg = 0.0;
  updatePrimitives();
  // Diagnostics of this state (flows, pressures), so that a frame written before the first step
  // reports the inlet flow that is about to enter rather than zeros.
  computeRhs({});
  updateDiagnostics();
  diag_.gasMass_kg = state_.initialMass_kg;
  diag_.massBalanceError = 0.0;
}

void GasSolver::updatePrimitives() {
  primitivesCurrent_ = true;
  const std::size_t n = state_.alpha.size();
  const bool parallel = n >= c_minParallelCells;
  double* pack = cellPack_.data();
  // p and u, and each cell's row of cellPack_ (the gradients are added to it below).
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t c = 0; c < n; ++c) {
    p_[c] = soundSpeed2_ * state_.alpha[c] / state_.eps[c];
    const double inv = 1.0 / state_.alpha[c];
    ux_[c] = state_.mx[c] * inv;
    uy_[c] = state_.my[c] * inv;
    uz_[c] = state_.mz[c] * inv;
    double* r = pack + c_packStride * c;
    r[c_packM] = state_.mx[c], r[c_packM + 1] = state_.my[c], r[c_packM + 2] = state_.mz[c];
    r[c_packEps] = state_.eps[c], r[c_packP] = p_[c];
    r[c_packU] = ux_[c], r[c_packU + 1] = uy_[c], r[c_packU + 2] = uz_[c];
  }
  const auto& top = faces_.top();
  outlet_.followCells(ux_, uy_, uz_);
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
    const double dp = outlet_.pressure_pa(t) - C[c_packP];
    gradX_[c] += a.x * dp, gradY_[c] += a.y * dp, gradZ_[c] += a.z * dp;
    C[c_packGradP] = gradX_[c], C[c_packGradP + 1] = gradY_[c], C[c_packGradP + 2] = gradZ_[c];
    const double mB = state_.eps[c] * outlet_.density_kg_m3(t);
    const Vec3d uB = outlet_.velocity_m_s(t);
    const double dm[3] = {mB * uB.x - C[c_packM], mB * uB.y - C[c_packM + 1], mB * uB.z - C[c_packM + 2]};
    double* G = C + c_packGradM;
    G[0] += dm[0] * a.x, G[1] += dm[0] * a.y;
    G[3] += dm[1] * a.x, G[4] += dm[1] * a.y;
    G[8] += dm[2] * a.z;
  }
}

void GasSolver::updateDiagnostics() {
  const auto& bottom = faces_.bottom();
  const auto& top = faces_.top();
  double pBottom = 0.0, pTop = 0.0;
  for (const BoundaryFace& f : bottom) pBottom += bottomFacePressure(f);
  for (std::size_t t = 0; t < top.size(); ++t) pTop += outlet_.pressure_pa(t);
  diag_.bottomPressure_pa = pBottom / static_cast<double>(bottom.size());
  diag_.topPressure_pa = pTop / static_cast<double>(top.size());
  double maxSpeed2 = 0.0;
  std::size_t fastest = 0;
  for (std::size_t c = 0; c < state_.alpha.size(); ++c) {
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
  computeRhs({});
  outlet_.computeRates(outletCells());
  const auto& r = state_.rates[0];
  return {r[0], r[1], r[2], r[3]};
}

void GasSolver::step(const CellForce& particles) {
  updatePrimitivesIfStale();
  computeRhs(particles);
  outlet_.computeRates(outletCells());
  updateDiagnostics();
  advance();
  primitivesCurrent_ = false;  // (the state has moved on)
  ++state_.steps;
  double massNow = 0.0;
  for (double a : state_.alpha) massNow += a * cellVolume_;
  diag_.gasMass_kg = massNow;
  diag_.massBalanceError = (massNow - state_.initialMass_kg - state_.integratedInflow_kg) / state_.initialMass_kg;
  if (!std::isfinite(massNow))
    throw InstabilityError("gas step " + std::to_string(state_.steps) + ": the gas state is not finite (its mass is " +
                           std::to_string(massNow) +
                           " kg): the gas solver blew up; use a smaller gas step "
                           "(fluid.steps_per_particle_step, integration.time_step_s)");
}

void GasSolver::advance() {
  const double h = config_.timeStep_s;
  const Ab3Coefficients ab3 = ab3Coefficients(state_.historyDepth);
  auto& rates = state_.rates;
  std::array<double*, GasState::c_fields> y{state_.alpha.data(), state_.mx.data(), state_.my.data(), state_.mz.data()};
  std::array<const double*, GasState::c_fields> f0, f1, f2;
  for (int q = 0; q < GasState::c_fields; ++q)
    f0[q] = rates[0][q].data(), f1[q] = rates[1][q].data(), f2[q] = rates[2][q].data();
  const std::size_t n = state_.cellCount();
#pragma omp parallel for schedule(static) if (n >= c_minParallelCells)
  for (std::size_t c = 0; c < n; ++c)
    for (int q = 0; q < GasState::c_fields; ++q) y[q][c] += ab3Increment(ab3, h, f0[q][c], f1[q][c], f2[q][c]);
  outlet_.advance(ab3, h);
  auto& inflow = state_.netInflowHistory_kg_s;
  inflow[2] = inflow[1];
  inflow[1] = inflow[0];
  inflow[0] = netInflow_;
  state_.integratedInflow_kg += ab3Increment(ab3, h, inflow[0], inflow[1], inflow[2]);
  state_.ageRates();
  state_.historyDepth = std::min(state_.historyDepth + 1, 2);
}

OutletCells GasSolver::outletCells() const noexcept { return {p_, ux_, uy_, uz_, state_.alpha, state_.eps}; }

void GasSolver::save(hid_t group) const {
  state_.save(group);
  outlet_.save(h5::createGroup(group, "outlet").get());
}

void GasSolver::restore(hid_t group, const std::string& file) {
  state_.restore(group, file);
  outlet_.restore(h5::openGroup(group, "outlet", file).get(), file);
  updatePrimitives();
}

void GasSolver::setGasState(const GasState& state) {
  if (state.cellCount() != state_.cellCount()) throw std::invalid_argument("GasSolver::setGasState: another grid");
  state_ = state;
  updatePrimitives();
}

}  // namespace fbmr::fluid
