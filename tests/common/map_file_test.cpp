// Unit tests of common/map_file.cpp: MapWriter + readMap round trip and readMap's checks.
#include "common/map_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "common/errors.h"
#include "tests/common/temp_dir.h"

namespace fbmr {
namespace {

VelocityMap makeMap(const std::string& method, const MapGrid& grid, double offset) {
  VelocityMap m;
  m.method = method;
  m.grid = grid;
  for (std::size_t i = 0; i < grid.pixelCount(); ++i) {
    m.velocity_m_s.push_back(i % 7 == 0 ? std::numeric_limits<double>::quiet_NaN() : offset + 1e-3 * i);
    m.weight.push_back(i % 7 == 0 ? 0.0 : 0.5 * i);
  }
  m.weightMeaning = "sum of slice weights";
  m.weightUnits = "1";
  m.parameters["gaussian_sigma_m"] = 1.165e-3;
  m.textParameters["note"] = "test";
  return m;
}

void writeFile(const std::string& path, const MapGrid& grid, const std::vector<VelocityMap>& maps) {
  h5::OutputFile file(path);
  writeMapFileHeader(file.root());
  MapWriter writer(file.root(), grid);
  for (const auto& m : maps) writer.write(m);
  file.commit();
}

std::string readError(const std::string& path, const std::string& method) {
  try {
    (void)readMap(path, method);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST(MapFile, WriteReadRoundTrip) {
  testing::TempDir dir;
  const std::string path = dir.file("maps.h5");
  MapGrid grid;
  grid.nx = 16;
  grid.nz = 12;
  const VelocityMap a = makeMap("frame1", grid, 0.1), b = makeMap("particle_gaussian", grid, -0.2);
  writeFile(path, grid, {a, b});

  EXPECT_EQ(listMaps(path), (std::vector<std::string>{"frame1", "particle_gaussian"}));
  const VelocityMap r = readMap(path, "particle_gaussian");
  EXPECT_EQ(r.method, "particle_gaussian");
  EXPECT_TRUE(r.grid == grid) << "expected " << grid.describe() << ", read " << r.grid.describe();
  ASSERT_EQ(r.velocity_m_s.size(), b.velocity_m_s.size());
  ASSERT_EQ(r.weight.size(), b.weight.size());
  // Bit-for-bit, NaN included.
  EXPECT_EQ(std::memcmp(r.velocity_m_s.data(), b.velocity_m_s.data(), b.velocity_m_s.size() * sizeof(double)), 0);
  EXPECT_EQ(r.weight, b.weight);
  EXPECT_TRUE(std::isnan(r.velocity_m_s[0]));
  EXPECT_EQ(r.velocity_m_s[1], -0.2 + 1e-3);
  EXPECT_EQ(r.weightMeaning, "sum of slice weights");
  EXPECT_EQ(r.weightUnits, "1");
  EXPECT_EQ(readMap(path, "frame1").velocity_m_s[5], 0.1 + 5e-3);
}

TEST(MapFile, MapOnAnotherGridIsALogicError) {
  testing::TempDir dir;
  h5::OutputFile file(dir.file("maps.h5"));
  MapWriter writer(file.root(), MapGrid{});
  MapGrid other;
  other.nx = 32;
  EXPECT_THROW(writer.write(makeMap("frame1", other, 0.0)), std::logic_error);
}

TEST(MapFile, MissingMethodListsTheMaps) {
  testing::TempDir dir;
  const std::string path = dir.file("maps.h5");
  const MapGrid grid;
  writeFile(path, grid, {makeMap("frame1", grid, 0.0), makeMap("frame2", grid, 0.0)});
  const std::string e = readError(path, "mr_type");
  EXPECT_NE(e.find(path + ": no map 'mr_type' (maps in file: frame1, frame2)"), std::string::npos) << "actual: " << e;
}

TEST(MapFile, WrongDatasetShapeIsRejected) {
  testing::TempDir dir;
  const std::string path = dir.file("maps.h5");
  const MapGrid grid;
  {
    h5::OutputFile file(path);
    writeMapFileHeader(file.root());
    MapWriter writer(file.root(), grid);
    h5::Handle g = h5::createGroup(writer.group(), "bad");
    const std::vector<double> small(12, 0.0);
    h5::writeDoubles(g.get(), "velocity_z", {3, 4}, small.data(), "m/s");
    const std::vector<double> full(grid.pixelCount(), 0.0);
    h5::writeDoubles(g.get(), "weight", {64, 64}, full.data(), "1");
    file.commit();
  }
  const std::string e = readError(path, "bad");
  EXPECT_NE(e.find(path + ": /maps/bad/velocity_z does not match the grid 64 x 64 pixels"), std::string::npos)
      << "actual: " << e;
}

TEST(MapFile, SnapshotFileIsNotAMapFile) {
  testing::TempDir dir;
  const std::string path = dir.file("other.h5");
  {
    h5::OutputFile file(path);
    h5::writeAttribute(file.root(), "format", std::string("fluidbed-mr snapshots"));
    file.commit();
  }
  const std::string e = readError(path, "frame1");
  EXPECT_NE(e.find(path + ": not a fluidbed-mr map file"), std::string::npos) << "actual: " << e;
}

TEST(MapFile, UnknownFormatVersionIsRejected) {
  testing::TempDir dir;
  const std::string path = dir.file("v2.h5");
  {
    h5::OutputFile file(path);
    h5::writeAttribute(file.root(), "format", std::string(c_mapFormat.name));
    h5::writeAttribute(file.root(), "format_version", std::int64_t{2});
    file.commit();
  }
  const std::string e = readError(path, "frame1");
  EXPECT_NE(e.find("map file format version 2 is not supported"), std::string::npos) << "actual: " << e;
}

}  // namespace
}  // namespace fbmr
