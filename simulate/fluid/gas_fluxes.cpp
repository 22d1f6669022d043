#include "simulate/fluid/gas_solver.h"

#include <algorithm>

// The gas solver's face fluxes: the interior faces' mass and momentum fluxes (gas_solver.h), the
// inlet's and the outlet's, the face-flux velocity, and the right-hand side as named passes.

namespace fbmr::fluid {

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

double GasSolver::inletMassFlux(const BoundaryFace& f) const noexcept {
  const double uIn = config_.inletInterstitial_m_s[faces_.annulusOfCell(f.cell)];
  return (state_.alpha[f.cell] / state_.eps[f.cell]) * config_.inletVoidage * uIn;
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
        faceValues_[c_faceValues * f.face] =
            interiorMassFlux(f, pack + c_packStride * f.left, pack + c_packStride * f.right);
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
    add(c, outlet_.massFlow_kg_s(t, state_.eps[c]), stencils_.topFlux[t]);
  }
  for (std::size_t c = 0; c < n; ++c) {
    const double inv = 1.0 / state_.alpha[c];
    recUx_[c] *= inv;
    recUy_[c] *= inv;
    recUz_[c] *= inv;
  }
}

void GasSolver::computeRhs(const CellForce& particles) {  // (updatePrimitives has filled cellPack_)
  interiorFluxPass();
  topLayerPass();
  const double inflow = inletPass(), outflow = outletPass();
  sourcePass(particles);
  netInflow_ = inflow - outflow;
  diag_.inletMassFlow_kg_s = inflow;
  diag_.outletMassFlow_kg_s = outflow;
}

void GasSolver::interiorFluxPass() {
  // Each face's mass and momentum fluxes (in parallel), then each cell's sum over its faces in
  // face order (the bits of one serial loop).
  auto& [mass, momX, momY, momZ] = state_.rates[0];
  const double mu = config_.gas.viscosity_pa_s;
  const double momentumDissipation = 0.5 * config_.momentumDissipation * soundSpeed_;  // m/s
  const std::size_t n = mass.size();
  const bool parallel = n >= c_minParallelCells;
  forEachFace(
      [&](const FaceGeometry& f) {
        const double* L = cellPack_.data() + c_packStride * f.left;
        const double* R = cellPack_.data() + c_packStride * f.right;
        const Vec3d& S = f.area_m2;
        const double epsF = 0.5 * (L[c_packEps] + R[c_packEps]);
        const double mdot = interiorMassFlux(f, L, R);                                                 // kg/s, L -> R
        const double pressureFlux = epsF * momentumDissipationPressure(f, L, R, momentumDissipation);  // times S: N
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
      },
      parallel);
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
}

inline double GasSolver::momentumDissipationPressure(const FaceGeometry& f, const double* L, const double* R,
                                                     double momentumDissipation_m_s) const noexcept {
  // A face pressure -xi_m c_T / 2 times the third difference of the normal mass flux m . n, which
  // damps the odd-even mode of m that the central mass flux cannot see.
  const double nx = f.normal.x, ny = f.normal.y, nz = f.normal.z;
  const Vec3d& d = f.leftToRight_m;
  const double* GL = L + c_packGradM;
  const double* GR = R + c_packGradM;
  auto term = [&](double na, int a, int b, double db) { return na * 0.5 * (GL[3 * a + b] + GR[3 * a + b]) * db; };
  // n . ((G_L + G_R) / 2) d = sum_ab n_a (G_L + G_R)_ab / 2 d_b: the terms that are not zero, in
  // the order of the full sum (the same bits as that sum).
  const double averagedSlope =
      f.inPlane ? ((term(nx, 0, 0, d.x) + term(nx, 0, 1, d.y)) + term(ny, 1, 0, d.x)) + term(ny, 1, 1, d.y)
                : term(nz, 2, 2, d.z);
  const double* mL = L + c_packM;
  const double* mR = R + c_packM;
  const double fluxThirdDifference = nx * (mR[0] - mL[0]) + ny * (mR[1] - mL[1]) + nz * (mR[2] - mL[2]) - averagedSlope;
  return -momentumDissipation_m_s * fluxThirdDifference;  // Pa
}

void GasSolver::topLayerPass() {
  // The in-plane faces of the top layer, serially in face order: the outlet's transverse terms.
  OutletBoundary::Transverse& lat = outlet_.transverse();
  for (auto* v : {&lat.mass, &lat.mx, &lat.my, &lat.mz}) std::fill(v->begin(), v->end(), 0.0);
  const CylindricalGrid& grid = faces_.grid();
  const std::size_t topLayerStart = grid.cellsPerLayer() * (grid.layers() - 1);
  const auto& interior = faces_.interior();
  for (const std::uint32_t k : topInPlaneFaces_) {
    const InteriorFace& f = interior[k];
    const std::size_t a = f.left - topLayerStart, b = f.right - topLayerStart;
    const double* v = faceValues_.data() + c_faceValues * k;
    const double mdot = v[0], fx = v[1], fy = v[2], fz = v[3];
    lat.mass[a] -= mdot;
    lat.mass[b] += mdot;
    lat.mx[a] -= fx;
    lat.my[a] -= fy;
    lat.mz[a] -= fz;
    lat.mx[b] += fx;
    lat.my[b] += fy;
    lat.mz[b] += fz;
  }
}

double GasSolver::inletPass() {
  // Superficial mass flux rho_c eps_in u_in through each distributor face (docs/physics.md 8.2;
  // eps_in at the face, not the first cell's eps, hazard 21), axial momentum mdot u_in.
  auto& [mass, momX, momY, momZ] = state_.rates[0];
  double inflow = 0.0;
  for (const BoundaryFace& f : faces_.bottom()) {
    const double uIn = config_.inletInterstitial_m_s[faces_.annulusOfCell(f.cell)];
    const double mdot = inletMassFlux(f) * f.areaMagnitude_m2;
    mass[f.cell] += mdot;
    momZ[f.cell] += mdot * uIn;
    inflow += mdot;
  }
  return inflow;
}

double GasSolver::outletPass() {
  // Fluxes from the boundary state (docs/physics.md 8.1).
  auto& [mass, momX, momY, momZ] = state_.rates[0];
  const auto& top = faces_.top();
  double outflow = 0.0;
  for (std::size_t t = 0; t < top.size(); ++t) {
    const std::size_t c = top[t].cell;
    const double mdot = outlet_.massFlow_kg_s(t, state_.eps[c]);
    const Vec3d u = outlet_.velocity_m_s(t);
    mass[c] -= mdot;
    momX[c] -= mdot * u.x;
    momY[c] -= mdot * u.y;
    momZ[c] -= mdot * u.z;
    outflow += mdot;
  }
  return outflow;
}

void GasSolver::sourcePass(const CellForce& particles) {
  // Cell sources: -eps V grad p (model A), -F_particles (the drag's reaction), alpha g V along -z;
  // then everything per unit volume.
  auto& [mass, momX, momY, momZ] = state_.rates[0];
  const std::vector<double>& eps = state_.eps;
  const double invV = 1.0 / cellVolume_, g = config_.gravity_m_s2;
  const bool withParticles = !particles.empty();
  const std::size_t n = mass.size();
#pragma omp parallel for schedule(static) if (n >= c_minParallelCells)
  for (std::size_t c = 0; c < n; ++c) {
    const double fx = withParticles ? particles.x_N[c] : 0.0, fy = withParticles ? particles.y_N[c] : 0.0,
                 fz = withParticles ? particles.z_N[c] : 0.0;
    momX[c] = (momX[c] - fx) * invV - eps[c] * gradX_[c];
    momY[c] = (momY[c] - fy) * invV - eps[c] * gradY_[c];
    momZ[c] = (momZ[c] - fz) * invV - eps[c] * gradZ_[c] - state_.alpha[c] * g;
    mass[c] *= invV;
  }
  OutletBoundary::Transverse& lat = outlet_.transverse();
  const CylindricalGrid& grid = faces_.grid();
  const std::size_t topLayerStart = grid.cellsPerLayer() * (grid.layers() - 1);
  for (std::size_t t = 0; t < lat.mass.size(); ++t) {
    const std::size_t c = topLayerStart + t;
    lat.mass[t] *= invV;
    // (The in-plane pressure gradient is the in-layer part of the least squares: the axial
    // neighbours' offsets have no x, y component, so they do not enter grad_x p, grad_y p.)
    lat.mx[t] = lat.mx[t] * invV - eps[c] * gradX_[c];
    lat.my[t] = lat.my[t] * invV - eps[c] * gradY_[c];
    lat.mz[t] *= invV;
  }
}

}  // namespace fbmr::fluid
