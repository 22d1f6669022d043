#include "common/map_file.h"

#include "common/errors.h"

namespace fbmr {

void writeMapFileHeader(hid_t root) { h5::writeFormat(root, c_mapFormat); }

MapWriter::MapWriter(hid_t root, const MapGrid& grid) : maps_(h5::createGroup(root, "maps")), grid_(grid) {
  const hid_t g = maps_.get();
  h5::writeAttribute(g, "nx", static_cast<std::int64_t>(grid.nx));
  h5::writeAttribute(g, "nz", static_cast<std::int64_t>(grid.nz));
  h5::writeAttribute(g, "pixel_x_m", grid.pixelX_m);
  h5::writeAttribute(g, "pixel_z_m", grid.pixelZ_m);
  h5::writeAttribute(g, "origin_x_m", grid.xMin_m());
  h5::writeAttribute(g, "origin_z_m", grid.zMin_m());
  h5::writeAttribute(g, "layout",
                     std::string("velocity_z[n][m]: row n along z from the distributor, column m along x"));
}

void writeGridScales(hid_t group, const MapGrid& grid) {
  std::vector<double> x(static_cast<std::size_t>(grid.nx)), z(static_cast<std::size_t>(grid.nz));
  for (int m = 0; m < grid.nx; ++m) x[static_cast<std::size_t>(m)] = grid.centreX_m(m);
  for (int n = 0; n < grid.nz; ++n) z[static_cast<std::size_t>(n)] = grid.centreZ_m(n);
  h5::writeDoubles(group, "x", {x.size()}, x.data(), "m");
  h5::writeDoubles(group, "z", {z.size()}, z.data(), "m");
  h5::makeDimensionScale(group, "x");
  h5::makeDimensionScale(group, "z");
}

void attachGridScales(hid_t group, const std::string& image) { h5::attachDimensionScales(group, image, {"z", "x"}); }

void MapWriter::write(const VelocityMap& map) {
  if (!(map.grid == grid_)) throw std::logic_error("map " + map.method + " is on a different grid");
  h5::Handle g = h5::createGroup(maps_.get(), map.method);
  const std::vector<hsize_t> dims{static_cast<hsize_t>(grid_.nz), static_cast<hsize_t>(grid_.nx)};
  h5::writeDoubles(g.get(), "velocity_z", dims, map.velocity_m_s.data(), "m/s");
  h5::writeDoubles(g.get(), "weight", dims, map.weight.data(), map.weightUnits);
  h5::writeAttribute(g.get(), "weight_meaning", map.weightMeaning);
  h5::writeAttribute(g.get(), "weight_units", map.weightUnits);
  if (!map.weightedSum.empty()) {
    h5::writeDoubles(g.get(), "weighted_sum", dims, map.weightedSum.data(), map.weightedSumUnits);
    h5::writeAttribute(g.get(), "weighted_sum_meaning", map.weightedSumMeaning);
  }
  writeGridScales(g.get(), grid_);
  for (const char* image : {"velocity_z", "weight", "weighted_sum"})
    if (h5::exists(g.get(), image)) attachGridScales(g.get(), image);
  for (const auto& [k, v] : map.parameters) h5::writeAttribute(g.get(), k, v);
  for (const auto& [k, v] : map.textParameters) h5::writeAttribute(g.get(), k, v);
}

namespace {
h5::Handle openMapFile(const std::string& path) { return h5::openFormatted(path, c_mapFormat); }
}  // namespace

std::vector<std::string> listMaps(const std::string& path) {
  h5::Handle file = openMapFile(path);
  h5::Handle maps = h5::openGroup(file.get(), "maps", path);
  return h5::childNames(maps.get());
}

VelocityMap readMap(const std::string& path, const std::string& method) {
  h5::Handle file = openMapFile(path);
  h5::Handle maps = h5::openGroup(file.get(), "maps", path);
  const std::string where = path + ": /maps";
  VelocityMap map;
  map.method = method;
  map.grid.nx = static_cast<int>(h5::readIntAttribute(maps.get(), "nx", where));
  map.grid.nz = static_cast<int>(h5::readIntAttribute(maps.get(), "nz", where));
  map.grid.pixelX_m = h5::readDoubleAttribute(maps.get(), "pixel_x_m", where);
  map.grid.pixelZ_m = h5::readDoubleAttribute(maps.get(), "pixel_z_m", where);
  if (map.grid.nx <= 0 || map.grid.nz <= 0 || !(map.grid.pixelX_m > 0) || !(map.grid.pixelZ_m > 0))
    throw IoError(where + ": invalid grid attributes (" + map.grid.describe() + ")");
  if (!h5::exists(maps.get(), method)) {
    std::string list;
    for (const auto& m : h5::childNames(maps.get())) list += (list.empty() ? "" : ", ") + m;
    throw IoError(path + ": no map '" + method + "' (maps in file: " + list + ")");
  }
  h5::Handle g = h5::openGroup(maps.get(), method, path);
  const std::vector<hsize_t> expected{static_cast<hsize_t>(map.grid.nz), static_cast<hsize_t>(map.grid.nx)};
  const bool ratioOfSums = h5::exists(g.get(), "weighted_sum");
  std::vector<const char*> datasets{"velocity_z", "weight"};
  if (ratioOfSums) datasets.push_back("weighted_sum");
  for (const char* name : datasets) {
    const auto shape = h5::shapeOf(g.get(), name, path);
    if (shape != expected)
      throw IoError(path + ": /maps/" + method + "/" + name + " does not match the grid " + map.grid.describe());
  }
  map.velocity_m_s = h5::readDoubles(g.get(), "velocity_z", path);
  map.weight = h5::readDoubles(g.get(), "weight", path);
  if (ratioOfSums) {
    map.weightedSum = h5::readDoubles(g.get(), "weighted_sum", path);
    map.weightedSumMeaning = h5::readStringAttribute(g.get(), "weighted_sum_meaning", path + ": /maps/" + method);
  }
  map.weightMeaning = h5::readStringAttribute(g.get(), "weight_meaning", path + ": /maps/" + method);
  map.weightUnits = h5::readStringAttribute(g.get(), "weight_units", path + ": /maps/" + method);
  return map;
}

}  // namespace fbmr
