// Thin RAII helpers over the HDF5 C API, used by every file reader and writer.
// Errors become IoError naming the file and the object; HDF5's own error printing is off.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fbmr::h5 {

// Owns one HDF5 identifier and closes it with the right H5?close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();
  hid_t get() const noexcept { return id_; }
  // Gives up ownership without closing (for a close whose failure must not be retried).
  hid_t release() noexcept {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }
  explicit operator bool() const noexcept { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// A file written under PATH.partial and renamed to PATH only by commit(): a run that stops early
// never leaves a file that looks complete. The destructor removes an uncommitted partial file.
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  hid_t root() const noexcept { return file_.get(); }
  const std::string& path() const noexcept { return path_; }
  void flush();
  // Sets the root attribute complete = 1, closes and renames. A failed close is never retried (the
  // id is released first); it throws ResourceError when the disk or the file size limit is full,
  // IoError otherwise, and the destructor then removes the partial file.
  void commit();
  // Closes the file as it stands (complete = 0) and renames it to `incompletePath` instead of
  // removing it: what a run cut short had written, under a name that is not the output's.
  void keepIncomplete(const std::string& incompletePath);

 private:
  std::string path_;
  std::string partialPath_;
  Handle file_;
  bool committed_ = false;
};

// Opens an existing file read-only; a missing, truncated or non-HDF5 file is an IoError, and so
// is an incomplete one (complete != 1) unless acceptIncomplete (the caller then judges it).
Handle openForReading(const std::string& path, bool acceptIncomplete = false);

// The kind of a fluidbed-mr file: root attributes `format` and `format_version`.
struct FileFormat {
  const char* name;  // e.g. "fluidbed-mr maps"
  std::int64_t version;
  const char* what;  // for messages: "map file", "snapshot recording", "state file"
};
void writeFormat(hid_t root, const FileFormat& format);
// openForReading, then checks the format and version, naming the file and what is wrong.
Handle openFormatted(const std::string& path, const FileFormat& format, bool acceptIncomplete = false);

Handle createGroup(hid_t parent, const std::string& name);
Handle openGroup(hid_t parent, const std::string& name, const std::string& file);
bool exists(hid_t parent, const std::string& path);
std::vector<std::string> childNames(hid_t group);

void writeAttribute(hid_t obj, const std::string& name, const std::string& value);
void writeAttribute(hid_t obj, const std::string& name, double value);
void writeAttribute(hid_t obj, const std::string& name, std::int64_t value);
bool hasAttribute(hid_t obj, const std::string& name);
std::string readStringAttribute(hid_t obj, const std::string& name, const std::string& where);
double readDoubleAttribute(hid_t obj, const std::string& name, const std::string& where);
std::int64_t readIntAttribute(hid_t obj, const std::string& name, const std::string& where);

// A whole dataset of doubles with shape dims and a `units` attribute.
void writeDoubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const double* data,
                  const std::string& units);
void writeInts(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const std::int64_t* data,
               const std::string& units);
// Shape of a dataset (IoError naming file and dataset if it is missing).
std::vector<hsize_t> shapeOf(hid_t parent, const std::string& name, const std::string& file);
std::vector<double> readDoubles(hid_t parent, const std::string& name, const std::string& file);
std::vector<std::int64_t> readInts(hid_t parent, const std::string& name, const std::string& file);

// Dimension scales (docs/formats.md, "Dimensions"), the netCDF-4 convention, so that
// xarray.open_dataset(FILE, engine="h5netcdf", group=GROUP) names every axis of a group's datasets
// and gives its coordinates. Every scale lives in the group of the datasets it labels.
// makeDimensionScale: the 1-d dataset `name` of parent becomes the coordinate of the dimension `name`.
void makeDimensionScale(hid_t parent, const std::string& name);
// Axis k of dataset `name` is the dimension scales[k] (each a dataset of parent made a scale).
void attachDimensionScales(hid_t parent, const std::string& name, const std::vector<std::string>& scales);
// A 1-d int64 coordinate first, first + 1, ..., first + n - 1 (units "1"), made a dimension scale.
void writeIndexScale(hid_t parent, const std::string& name, hsize_t n, std::int64_t first = 0);
// The dimension scale `component` of 3-vectors: the strings "x", "y", "z".
void writeComponentScale(hid_t parent);

// A chunked dataset whose first dimension grows by append() (rows of rowShape).
class AppendableDataset {
 public:
  AppendableDataset(hid_t parent, const std::string& name, std::vector<hsize_t> rowShape, hid_t memType,
                    const std::string& units);
  void append(const void* row);
  hsize_t rows() const noexcept { return rows_; }

 private:
  Handle dataset_;
  std::vector<hsize_t> rowShape_;
  hid_t memType_;
  hsize_t rows_ = 0;
};

// Reads row `row` of a dataset whose first dimension counts rows, into out (doubles or int64).
void readRow(hid_t dataset, hsize_t row, hid_t memType, void* out, const std::string& where);

}  // namespace fbmr::h5
