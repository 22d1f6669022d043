// Per-cell least-squares stencils of the gas solver, exact for linear fields on every cell of the
// cylindrical grid (axis sectors, non-conforming annulus interfaces, top and bottom layers).
//
// Gradient of a cell field phi (pressure, each component of m): with d_e = x_nb - x_c the centroid
// offsets of the cell's interior-face neighbours and weights w_e = A_e / |d_e|^2,
//   grad phi_c = M_c^-1 sum_e w_e d_e (phi_nb - phi_c),   M_c = sum_e w_e d_e d_e^T,
// which minimises sum_e w_e (grad phi . d_e - (phi_nb - phi_c))^2: for phi = a + b . x every
// residual vanishes at grad phi = b, so b is returned whatever the cell's shape. The interior
// neighbours enter, and for a top cell the outlet face with the outlet's boundary state (its offset
// d = dz/2 e_z and weight A / d^2 give the top cell (p_b - (p_N + p_N-1)/2) / dz, the Green-Gauss
// value, which ties the column's pressure to the outlet state). The bottom face's pressure is an
// extrapolation of the two bottom cells and the wall's a copy of the cell's, neither a sample of the
// field: they do not enter. Every cell has neighbours along x, y (in its layer) and z (the layer
// above or below), so M_c is invertible when there are >= 2 layers.
//
// Velocity from the face mass fluxes: with outward unit normals n_f and areas A_f of the faces that
// carry a flux (interior, distributor, outlet; not the wall, where the flux is zero by the full-slip
// condition rather than by the flow),
//   m_c = N_c^-1 sum_f n_f mdot_f,   N_c = sum_f A_f n_f n_f^T,
// the least-squares fit of sum_f A_f (m . n_f - mdot_f / A_f)^2: exact for a uniform m (mdot_f =
// m . S_f on every face), and the mean of the two axial flux densities in a column, where the
// cell-centred m may carry an odd-even mode.
//
// The matrices are inverted once (Eigen); the solver's loops apply the coefficient vectors.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "simulate/fluid/gas_faces.h"

namespace fbmr::fluid {

struct LeastSquaresStencils {
  // Per entry e of the cells' interior-face lists: grad phi_c = sum_e gradient[e] (phi_nb - phi_c) (1/m).
  std::vector<Vec3d> gradient;
  // Per entry e: m_c = sum_e flux[e] mdot_out,e + the boundary faces' terms (1/m^2).
  std::vector<Vec3d> flux;
  // Per GasFaces::bottom() / top() face: its cell's coefficient of the outward mass flux (1/m^2).
  std::vector<Vec3d> bottomFlux, topFlux;
  // Per GasFaces::top() face: its cell's coefficient of (phi_b - phi_c), phi_b the outlet state (1/m).
  std::vector<Vec3d> topGradient;
};

// cellFaceOffset / cellFace: each cell's interior faces (indices into faces.interior()), the
// solver's lists. Throws std::invalid_argument if a cell's matrix is singular (a grid of one layer).
LeastSquaresStencils buildLeastSquaresStencils(const GasFaces& faces, std::span<const std::uint32_t> cellFaceOffset,
                                               std::span<const std::uint32_t> cellFace);

}  // namespace fbmr::fluid
