// Velocity maps in HDF5 (docs/formats.md), written by average and mrsim, read by compare:
//   /maps                      attributes: grid (nx, nz, pixel_x_m, pixel_z_m, origin_x_m, origin_z_m)
//   /maps/<method>/velocity_z  (nz, nx)  m/s, NaN where undefined
//   /maps/<method>/weight      (nz, nx)  what stands behind each pixel (see weight_meaning)
//   /maps/<method>/weighted_sum (nz, nx) where a map is a ratio of sums (average's): its numerator,
//                                        so that maps of several runs merge exactly (see
//                                        weighted_sum_meaning; average/averaging_methods.h)
//   /maps/<method>             attributes: weight_meaning, weight_units, and method parameters
//   /maps/<method>/x, z        (nx), (nz) m, pixel centres: the dimension scales of the maps
// Root attributes: format = "fluidbed-mr maps", format_version, complete; plus /scene, /provenance.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/h5.h"
#include "common/map_grid.h"

namespace fbmr {

inline constexpr h5::FileFormat c_mapFormat{"fluidbed-mr maps", 1, "map file"};

struct VelocityMap {
  std::string method;  // frame1, frame2, particle_tophat, ..., mr_type
  MapGrid grid;
  std::vector<double> velocity_m_s;  // nz * nx, [n][m], NaN where undefined
  std::vector<double> weight;        // nz * nx
  std::string weightMeaning;         // e.g. "sum of slice weights"
  std::string weightUnits;           // e.g. "1", "m^3"
  std::vector<double> weightedSum;   // nz * nx, or empty: a map that is not a ratio of sums
  std::string weightedSumMeaning, weightedSumUnits;
  std::map<std::string, double> parameters;  // method parameters, stored as attributes
  std::map<std::string, std::string> textParameters;
};

// Creates /maps with the grid attributes in an open output file and writes maps into it.
class MapWriter {
 public:
  MapWriter(hid_t root, const MapGrid& grid);
  void write(const VelocityMap& map);
  hid_t group() const noexcept { return maps_.get(); }

 private:
  h5::Handle maps_;
  MapGrid grid_;
};

// Writes the pixel centres x (nx) and z (nz), m, into group as the dimension scales of images
// [n][m] on the grid (docs/formats.md, "Dimensions"); attachGridScales labels one such image.
void writeGridScales(hid_t group, const MapGrid& grid);
void attachGridScales(hid_t group, const std::string& image);

// Writes the root format attributes of a map file.
void writeMapFileHeader(hid_t root);

// Names of the maps in a file (validates format and version).
std::vector<std::string> listMaps(const std::string& path);
// Reads one map, checking format, version, grid attributes and dataset shapes.
VelocityMap readMap(const std::string& path, const std::string& method);

}  // namespace fbmr
