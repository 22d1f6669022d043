// The gas cells of the cylindrical grid as XDMF cells, for recordings (docs/formats.md, "Gas grid").
//
// A cell of annulus i >= 1 is the annular sector r_i <= r < r_i+1, theta_j <= theta < theta_j+1,
// drawn as the hexahedron of its 8 corners (r_i and r_i+1 at theta_j and theta_j+1, z at the layer's
// bottom and top): its curved faces become planes, so it holds the fraction
// sin(dtheta) / dtheta of the sector's volume (dtheta = 2 pi / N_theta,i). The 4 cells of annulus 0
// touch the axis: each is the wedge of the axis and its 2 outer corners (fraction 2 / pi).
// Corners sit at r (cos theta_j, sin theta_j) with the grid's own sector planes, so a corner's
// radius is the grid's annulus radius to round-off. VTK's point order: a hexahedron's bottom face
// counter-clockwise seen from +z, then the top face; a wedge's bottom triangle clockwise seen from +z
// (its normal points away from the top), then the top.
#pragma once

#include "common/snapshot_file.h"
#include "simulate/fluid/cylindrical_grid.h"

namespace fbmr::fluid {

GasGridGeometry cellCorners(const CylindricalGrid& grid);

}  // namespace fbmr::fluid
