#include "simulate/fluid/least_squares_stencils.h"

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace fbmr::fluid {
namespace {

Eigen::Vector3d toEigen(const Vec3d& v) { return {v.x, v.y, v.z}; }
Vec3d fromEigen(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// M^-1, or an error naming the cell if M is singular relative to its own scale.
Eigen::Matrix3d invert(const Eigen::Matrix3d& m, std::size_t cell, const char* what) {
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
  if (lu.rank() < 3)
    throw std::invalid_argument(std::string("gas solver: the least-squares ") + what + " matrix of cell " +
                                std::to_string(cell) + " is singular (a grid of one layer has no axial neighbours)");
  return lu.inverse();
}

}  // namespace

LeastSquaresStencils buildLeastSquaresStencils(const GasFaces& faces, std::span<const std::uint32_t> cellFaceOffset,
                                               std::span<const std::uint32_t> cellFace) {
  const auto& interior = faces.interior();
  const auto& centroid = faces.centroids();
  const std::size_t n = faces.cellCount();
  LeastSquaresStencils out;
  out.gradient.resize(cellFace.size());
  out.flux.resize(cellFace.size());
  // The boundary faces' outward normals per cell (a cell has at most one bottom and one top face).
  std::vector<Eigen::Matrix3d> boundaryFlux(n, Eigen::Matrix3d::Zero()), boundaryGradient(n, Eigen::Matrix3d::Zero());
  for (const auto* list : {&faces.bottom(), &faces.top()})
    for (const BoundaryFace& f : *list) {
      const Eigen::Vector3d normal = toEigen(f.area_m2) / f.areaMagnitude_m2;
      boundaryFlux[f.cell] += f.areaMagnitude_m2 * normal * normal.transpose();
    }
  // The outlet face's offset from its cell's centroid (weight A / d^2, as the interior neighbours).
  auto outletOffset = [&](const BoundaryFace& f) {
    return Eigen::Vector3d(toEigen(f.centroid_m) - toEigen(centroid[f.cell]));
  };
  for (const BoundaryFace& f : faces.top()) {
    const Eigen::Vector3d d = outletOffset(f);
    boundaryGradient[f.cell] += (f.areaMagnitude_m2 / d.squaredNorm()) * d * d.transpose();
  }
  std::vector<Eigen::Matrix3d> fluxInverse(n), gradientInverse(n);
  for (std::size_t c = 0; c < n; ++c) {
    Eigen::Matrix3d gradientMatrix = boundaryGradient[c], fluxMatrix = boundaryFlux[c];
    for (std::uint32_t e = cellFaceOffset[c]; e < cellFaceOffset[c + 1]; ++e) {
      const InteriorFace& f = interior[cellFace[e]];
      const double sign = f.left == c ? 1.0 : -1.0;
      const Eigen::Vector3d d = sign * toEigen(f.leftToRight_m),
                            normal = sign * toEigen(f.area_m2) / f.areaMagnitude_m2;
      gradientMatrix += (f.areaMagnitude_m2 / d.squaredNorm()) * d * d.transpose();
      fluxMatrix += f.areaMagnitude_m2 * normal * normal.transpose();
    }
    gradientInverse[c] = invert(gradientMatrix, c, "gradient");
    fluxInverse[c] = invert(fluxMatrix, c, "face-flux");
    for (std::uint32_t e = cellFaceOffset[c]; e < cellFaceOffset[c + 1]; ++e) {
      const InteriorFace& f = interior[cellFace[e]];
      const double sign = f.left == c ? 1.0 : -1.0;
      const Eigen::Vector3d d = sign * toEigen(f.leftToRight_m),
                            normal = sign * toEigen(f.area_m2) / f.areaMagnitude_m2;
      out.gradient[e] = fromEigen(gradientInverse[c] * ((f.areaMagnitude_m2 / d.squaredNorm()) * d));
      out.flux[e] = fromEigen(fluxInverse[c] * normal);
    }
  }
  auto boundaryCoefficients = [&](const std::vector<BoundaryFace>& list) {
    std::vector<Vec3d> coefficients;
    for (const BoundaryFace& f : list)
      coefficients.push_back(fromEigen(fluxInverse[f.cell] * (toEigen(f.area_m2) / f.areaMagnitude_m2)));
    return coefficients;
  };
  out.bottomFlux = boundaryCoefficients(faces.bottom());
  out.topFlux = boundaryCoefficients(faces.top());
  for (const BoundaryFace& f : faces.top()) {
    const Eigen::Vector3d d = outletOffset(f);
    out.topGradient.push_back(fromEigen(gradientInverse[f.cell] * ((f.areaMagnitude_m2 / d.squaredNorm()) * d)));
  }
  return out;
}

}  // namespace fbmr::fluid
