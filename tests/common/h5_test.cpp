// Unit tests of common/h5.cpp: OutputFile's PATH.partial discipline and openForReading's checks.
#include "common/h5.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "common/errors.h"
#include "common/map_file.h"
#include "tests/common/temp_dir.h"

namespace fbmr {
namespace {

namespace fs = std::filesystem;

std::string openError(const std::string& path) {
  try {
    (void)h5::openForReading(path);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

// A small, complete map file at path.
void writeMapFile(const std::string& path) {
  h5::OutputFile file(path);
  writeMapFileHeader(file.root());
  const MapGrid grid;
  MapWriter writer(file.root(), grid);
  VelocityMap map;
  map.method = "particle_tophat";
  map.grid = grid;
  map.velocity_m_s.assign(grid.pixelCount(), 0.25);
  map.weight.assign(grid.pixelCount(), 3.0);
  map.weightUnits = "1";
  writer.write(map);
  file.commit();
}

TEST(OutputFile, OnlyPartialExistsUntilCommit) {
  testing::TempDir dir;
  const std::string path = dir.file("out.h5");
  {
    h5::OutputFile file(path);
    EXPECT_EQ(file.path(), path);
    EXPECT_TRUE(fs::exists(path + ".partial")) << "expected " << path << ".partial while writing";
    EXPECT_FALSE(fs::exists(path)) << "expected no " << path << " before commit";
    h5::writeAttribute(file.root(), "note", std::string("hello"));
    file.flush();
    EXPECT_FALSE(fs::exists(path));
    file.commit();
    EXPECT_TRUE(fs::exists(path));
    EXPECT_FALSE(fs::exists(path + ".partial"));
  }
  EXPECT_TRUE(fs::exists(path)) << "a committed file survives its writer";
  h5::Handle f = h5::openForReading(path);
  EXPECT_EQ(h5::readIntAttribute(f.get(), "complete", path), 1);
  EXPECT_EQ(h5::readStringAttribute(f.get(), "note", path), "hello");
}

TEST(OutputFile, UncommittedFileIsRemoved) {
  testing::TempDir dir;
  const std::string path = dir.file("out.h5");
  {
    h5::OutputFile file(path);
    h5::writeAttribute(file.root(), "x", 1.5);
    ASSERT_TRUE(fs::exists(path + ".partial"));
  }
  EXPECT_FALSE(fs::exists(path + ".partial")) << "expected the partial file removed by the destructor";
  EXPECT_FALSE(fs::exists(path));
}

TEST(OutputFile, UnwritableDirectoryIsAnIoError) {
  testing::TempDir dir;
  const std::string path = dir.file("no/such/dir/out.h5");
  try {
    h5::OutputFile file(path);
    ADD_FAILURE() << "expected an IoError creating " << path;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(OpenForReading, MissingFile) {
  testing::TempDir dir;
  const std::string path = dir.file("missing.h5");
  const std::string e = openError(path);
  EXPECT_NE(e.find(path + ": no such file"), std::string::npos) << "actual: " << e;
}

TEST(OpenForReading, NotAnHdf5File) {
  testing::TempDir dir;
  const std::string path = dir.file("text.h5");
  std::ofstream(path) << "this is not HDF5\n";
  const std::string e = openError(path);
  EXPECT_NE(e.find(path + ": not an HDF5 file"), std::string::npos) << "actual: " << e;
}

TEST(OpenForReading, TruncatedFile) {
  testing::TempDir dir;
  const std::string path = dir.file("maps.h5");
  writeMapFile(path);
  ASSERT_EQ(openError(path), "") << "the intact file opens";
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 2);
  const std::string e = openError(path);
  ASSERT_FALSE(e.empty()) << "expected an IoError for a file truncated from " << size << " to " << size / 2 << " bytes";
  EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << "expected the message to start with the file name; actual: " << e;
}

TEST(OpenForReading, IncompleteFile) {
  testing::TempDir dir;
  const std::string path = dir.file("incomplete.h5");
  {
    h5::Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    ASSERT_TRUE(f);
    h5::writeAttribute(f.get(), "complete", std::int64_t{0});
  }
  const std::string e = openError(path);
  EXPECT_NE(e.find(path + ": incomplete file"), std::string::npos) << "actual: " << e;
}

TEST(OpenForReading, ForeignHdf5File) {
  testing::TempDir dir;
  const std::string path = dir.file("foreign.h5");
  { h5::Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)); }
  const std::string e = openError(path);
  EXPECT_NE(e.find(path + ": not a fluidbed-mr file"), std::string::npos) << "actual: " << e;
}

TEST(H5Datasets, DoublesIntsAndAppendRoundTrip) {
  testing::TempDir dir;
  const std::string path = dir.file("data.h5");
  {
    h5::OutputFile file(path);
    const std::vector<double> d{1.5, -2.25, 3.0, 4.0, 5.0, 6.0};
    const std::vector<std::int64_t> i{7, -8, 9};
    h5::writeDoubles(file.root(), "d", {2, 3}, d.data(), "m");
    h5::writeInts(file.root(), "i", {3}, i.data(), "1");
    h5::Handle g = h5::createGroup(file.root(), "g");
    h5::AppendableDataset rows(g.get(), "rows", {2}, H5T_NATIVE_DOUBLE, "s");
    const double r0[2] = {0.5, 1.5}, r1[2] = {2.5, 3.5};
    rows.append(r0);
    rows.append(r1);
    EXPECT_EQ(rows.rows(), 2u);
    file.commit();
  }
  h5::Handle f = h5::openForReading(path);
  EXPECT_EQ(h5::shapeOf(f.get(), "d", path), (std::vector<hsize_t>{2, 3}));
  EXPECT_EQ(h5::readDoubles(f.get(), "d", path), (std::vector<double>{1.5, -2.25, 3.0, 4.0, 5.0, 6.0}));
  EXPECT_EQ(h5::readInts(f.get(), "i", path), (std::vector<std::int64_t>{7, -8, 9}));
  EXPECT_TRUE(h5::exists(f.get(), "g/rows"));
  EXPECT_FALSE(h5::exists(f.get(), "g/nothing"));
  EXPECT_FALSE(h5::exists(f.get(), "none/rows"));
  EXPECT_EQ(h5::shapeOf(f.get(), "g/rows", path), (std::vector<hsize_t>{2, 2}));
  EXPECT_EQ(h5::readDoubles(f.get(), "g/rows", path), (std::vector<double>{0.5, 1.5, 2.5, 3.5}));
  EXPECT_THROW((void)h5::shapeOf(f.get(), "missing", path), IoError);
}

// Positions stored as integers (another writer's choice of type) are read as the same numbers:
// the readers convert to float64 through HDF5 (H5Dread with H5T_NATIVE_DOUBLE), whole datasets
// and rows alike, so an integer-typed file is neither misread nor read as zeros.
TEST(ReadDoubles, IntegerDatasetsAreConvertedExactly) {
  testing::TempDir dir;
  const std::string path = dir.file("ints.h5");
  const std::vector<std::int32_t> values{-3, 0, 7, 2000000000, -2000000000, 12};
  {
    h5::OutputFile file(path);
    const hsize_t dims[2] = {2, 3};
    h5::Handle space(H5Screate_simple(2, dims, nullptr));
    h5::Handle ds(
        H5Dcreate2(file.root(), "position", H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    ASSERT_GE(H5Dwrite(ds.get(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    ds = h5::Handle();
    file.commit();
  }
  h5::Handle f = h5::openForReading(path);
  const std::vector<double> all = h5::readDoubles(f.get(), "position", path);
  ASSERT_EQ(all.size(), values.size());
  for (std::size_t k = 0; k < values.size(); ++k) EXPECT_EQ(all[k], static_cast<double>(values[k])) << k;
  h5::Handle ds(H5Dopen2(f.get(), "position", H5P_DEFAULT));
  double row[3] = {};
  h5::readRow(ds.get(), 1, H5T_NATIVE_DOUBLE, row, path + ": /position");
  EXPECT_EQ(row[0], 2000000000.0);
  EXPECT_EQ(row[1], -2000000000.0);
  EXPECT_EQ(row[2], 12.0);
}

}  // namespace
}  // namespace fbmr
