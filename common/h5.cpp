#include "common/h5.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include <hdf5_hl.h>

#include "common/errors.h"

namespace fbmr::h5 {

namespace {

// Silence HDF5's own error stack printing once: our errors are one clear line each. And no
// library shutdown at exit: every file is closed by its Handle, and the shutdown would close again
// a file whose H5Fclose failed (a full disk), which crashes inside HDF5 (SIGSEGV in H5F__close_cb).
// H5dont_atexit only takes effect as the first HDF5 call, which this is (every entry point here
// calls silence() first).
struct SilenceHdf5 {
  SilenceHdf5() {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const SilenceHdf5& silence() {
  static SilenceHdf5 s;
  return s;
}

std::string fileOf(hid_t obj) {
  char buf[4096];
  ssize_t n = H5Fget_name(obj, buf, sizeof buf);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("<hdf5>");
}

// Files in which a write ran out of space. Their objects are abandoned, never closed: closing a
// dataset flushes its cached chunks into the full file again, and HDF5 (1.10) can crash there.
// The process is about to exit with the error; the partial file is removed by its OutputFile.
std::set<std::string>& filesOutOfSpace() {
  static std::set<std::string> files;
  return files;
}

bool inFileOutOfSpace(hid_t obj) { return !filesOutOfSpace().empty() && filesOutOfSpace().count(fileOf(obj)) > 0; }

// A write that failed for want of space (errno ENOSPC, or EFBIG past the file size limit) is a
// ResourceError (exit 6); any other failure an IoError.
[[noreturn]] void fail(hid_t obj, const std::string& what) {
  const int error = errno;
  if (error == ENOSPC || error == EFBIG) filesOutOfSpace().insert(fileOf(obj));
  if (error == ENOSPC || error == EFBIG)
    throw ResourceError(fileOf(obj) + ": " + what +
                        ": the disk (or the file size limit) is full: " + std::strerror(error));
  throw IoError(fileOf(obj) + ": " + what);
}

Handle check(hid_t id, hid_t context, const std::string& what) {
  if (id < 0) fail(context, what);
  return Handle(id);
}

Handle stringType(std::size_t length) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), length == 0 ? 1 : length);
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  return t;
}

Handle openAttribute(hid_t obj, const std::string& name, const std::string& where) {
  (void)silence();
  if (H5Aexists(obj, name.c_str()) <= 0) throw IoError(where + ": missing attribute '" + name + "'");
  return check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), obj, "cannot open attribute " + name);
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    Handle tmp(std::move(*this));
    id_ = o.id_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ < 0) return;
  const H5I_type_t type = H5Iget_type(id_);
  const bool fileObject = type == H5I_FILE || type == H5I_GROUP || type == H5I_DATASET || type == H5I_ATTR;
  if (fileObject && inFileOutOfSpace(id_)) return;
  switch (type) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    case H5I_DATASPACE:
      H5Sclose(id_);
      break;
    case H5I_DATATYPE:
      H5Tclose(id_);
      break;
    case H5I_ATTR:
      H5Aclose(id_);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id_);
      break;
    default:
      break;
  }
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)), partialPath_(path_ + ".partial") {
  (void)silence();
  // STRONG close: commit() closes every object still open in the file, so the data is on disk
  // before the file gets its final name (a reader can never see a renamed, unflushed file).
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  errno = 0;
  hid_t id = H5Fcreate(partialPath_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (id < 0) {
    const int error = errno;
    std::error_code ec;
    std::filesystem::remove(partialPath_, ec);  // H5Fcreate may have made it before failing
    const std::string what = path_ + ": cannot create output file (" + partialPath_ + ")" +
                             (error ? ": " + std::string(std::strerror(error)) : std::string());
    if (error == ENOSPC || error == EFBIG) throw ResourceError(what);
    throw IoError(what);
  }
  file_ = Handle(id);
  writeAttribute(root(), "complete", std::int64_t{0});
}

OutputFile::~OutputFile() {
  if (committed_) return;
  file_ = Handle();
  std::error_code ec;
  std::filesystem::remove(partialPath_, ec);
}

void OutputFile::flush() {
  errno = 0;
  if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) fail(file_.get(), "cannot flush the output file");
}

void OutputFile::commit() {
  Handle attr(H5Aopen(root(), "complete", H5P_DEFAULT));
  const std::int64_t one = 1;
  errno = 0;
  const bool marked = attr && H5Awrite(attr.get(), H5T_NATIVE_INT64, &one) >= 0;
  attr = Handle();
  const bool closed = H5Fclose(file_.release()) >= 0;
  if (!marked || !closed) {
    if (errno == ENOSPC || errno == EFBIG)
      throw ResourceError(path_ + ": the disk (or the file size limit) is full: " + std::strerror(errno) +
                          "; nothing was committed");
    throw IoError(path_ + ": " + (marked ? "closing" : "marking") + " the output file failed; nothing was committed");
  }
  std::error_code ec;
  std::filesystem::rename(partialPath_, path_, ec);
  if (ec) throw IoError(path_ + ": cannot rename " + partialPath_ + ": " + ec.message());
  committed_ = true;
}

void OutputFile::keepIncomplete(const std::string& incompletePath) {
  if (inFileOutOfSpace(root()))
    throw ResourceError(path_ + ": the disk (or the file size limit) is full; nothing can be kept");
  const bool closed = H5Fclose(file_.release()) >= 0;  // released first: never closed twice
  if (!closed) throw IoError(path_ + ": closing the output file failed");
  std::error_code ec;
  std::filesystem::rename(partialPath_, incompletePath, ec);
  if (ec) throw IoError(incompletePath + ": cannot rename " + partialPath_ + ": " + ec.message());
  committed_ = true;  // kept: the destructor must not remove it
}

Handle openForReading(const std::string& path, bool acceptIncomplete) {
  (void)silence();
  if (!std::filesystem::exists(path)) throw IoError(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw IoError(path + ": not an HDF5 file (or its header is damaged)");
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw IoError(path + ": cannot open HDF5 file (truncated or corrupt?)");
  Handle file(id);
  if (H5Aexists(id, "complete") <= 0) throw IoError(path + ": not a fluidbed-mr file (no 'complete' attribute)");
  if (!acceptIncomplete && readIntAttribute(id, "complete", path) != 1)
    throw IoError(path + ": incomplete file (the run that wrote it did not finish)");
  return file;
}

void writeFormat(hid_t root, const FileFormat& format) {
  writeAttribute(root, "format", std::string(format.name));
  writeAttribute(root, "format_version", format.version);
}

Handle openFormatted(const std::string& path, const FileFormat& format, bool acceptIncomplete) {
  Handle file = openForReading(path, acceptIncomplete);
  const hid_t root = file.get();
  if (!hasAttribute(root, "format") || readStringAttribute(root, "format", path) != format.name)
    throw IoError(path + ": not a fluidbed-mr " + format.what + " (format attribute)");
  const auto version = readIntAttribute(root, "format_version", path);
  if (version != format.version)
    throw IoError(path + ": " + format.what + " format version " + std::to_string(version) +
                  " is not supported (this build reads " + std::to_string(format.version) + ")");
  return file;
}

Handle createGroup(hid_t parent, const std::string& name) {
  return check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), parent,
               "cannot create group " + name);
}

Handle openGroup(hid_t parent, const std::string& name, const std::string& file) {
  if (!exists(parent, name)) throw IoError(file + ": missing group '" + name + "'");
  hid_t id = H5Gopen2(parent, name.c_str(), H5P_DEFAULT);
  if (id < 0) throw IoError(file + ": cannot open group '" + name + "' (truncated or corrupt?)");
  return Handle(id);
}

bool exists(hid_t parent, const std::string& path) {
  (void)silence();
  // Check each component, as H5Lexists requires the intermediate links to exist.
  std::size_t pos = 0;
  while (true) {
    std::size_t next = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, next);
    if (!prefix.empty() && prefix != "/" && H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next;
  }
}

std::vector<std::string> childNames(hid_t group) {
  std::vector<std::string> names;
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0) return names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char buf[1024];
    ssize_t n = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, buf, sizeof buf, H5P_DEFAULT);
    if (n > 0) names.emplace_back(buf, static_cast<std::size_t>(n));
  }
  return names;
}

void writeAttribute(hid_t obj, const std::string& name, const std::string& value) {
  Handle type = stringType(value.size());
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr = check(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), obj,
                      "cannot write attribute " + name);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  H5Awrite(attr.get(), type.get(), padded.data());
}

void writeAttribute(hid_t obj, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr = check(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), obj,
                      "cannot write attribute " + name);
  H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value);
}

void writeAttribute(hid_t obj, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr = check(H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), obj,
                      "cannot write attribute " + name);
  H5Awrite(attr.get(), H5T_NATIVE_INT64, &value);
}

bool hasAttribute(hid_t obj, const std::string& name) {
  (void)silence();
  return H5Aexists(obj, name.c_str()) > 0;
}

std::string readStringAttribute(hid_t obj, const std::string& name, const std::string& where) {
  Handle attr = openAttribute(obj, name, where);
  Handle type(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_STRING) throw IoError(where + ": attribute '" + name + "' is not a string");
  if (H5Tis_variable_str(type.get()) > 0) {
    char* text = nullptr;
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));  // h5py writes UTF-8 variable-length strings
    if (H5Aread(attr.get(), mem.get(), &text) < 0) throw IoError(where + ": cannot read attribute '" + name + "'");
    std::string s = text ? text : "";
    H5free_memory(text);
    return s;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string s(size, '\0');
  if (H5Aread(attr.get(), type.get(), s.data()) < 0) throw IoError(where + ": cannot read attribute '" + name + "'");
  s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
  return s;
}

double readDoubleAttribute(hid_t obj, const std::string& name, const std::string& where) {
  Handle attr = openAttribute(obj, name, where);
  double v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) throw IoError(where + ": cannot read attribute '" + name + "'");
  return v;
}

std::int64_t readIntAttribute(hid_t obj, const std::string& name, const std::string& where) {
  Handle attr = openAttribute(obj, name, where);
  std::int64_t v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, &v) < 0) throw IoError(where + ": cannot read attribute '" + name + "'");
  return v;
}

namespace {
void writeArray(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, hid_t fileType, hid_t memType,
                const void* data, const std::string& units) {
  Handle space =
      check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), parent, "bad shape for " + name);
  Handle ds = check(H5Dcreate2(parent, name.c_str(), fileType, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    parent, "cannot create dataset " + name);
  errno = 0;
  if (H5Dwrite(ds.get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail(parent, "cannot write " + name);
  writeAttribute(ds.get(), "units", units);
}

Handle openDataset(hid_t parent, const std::string& name, const std::string& file) {
  if (!exists(parent, name)) throw IoError(file + ": missing dataset '" + name + "'");
  hid_t id = H5Dopen2(parent, name.c_str(), H5P_DEFAULT);
  if (id < 0) throw IoError(file + ": cannot open dataset '" + name + "' (truncated or corrupt?)");
  return Handle(id);
}

template <class T>
std::vector<T> readAll(hid_t parent, const std::string& name, const std::string& file, hid_t memType) {
  Handle ds = openDataset(parent, name, file);
  Handle space(H5Dget_space(ds.get()));
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<T> out(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (n > 0 && H5Dread(ds.get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw IoError(file + ": cannot read dataset '" + name + "' (truncated or corrupt?)");
  return out;
}
}  // namespace

void writeDoubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const double* data,
                  const std::string& units) {
  writeArray(parent, name, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, units);
}

void writeInts(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const std::int64_t* data,
               const std::string& units) {
  writeArray(parent, name, dims, H5T_STD_I64LE, H5T_NATIVE_INT64, data, units);
}

std::vector<hsize_t> shapeOf(hid_t parent, const std::string& name, const std::string& file) {
  Handle ds = openDataset(parent, name, file);
  Handle space(H5Dget_space(ds.get()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::vector<double> readDoubles(hid_t parent, const std::string& name, const std::string& file) {
  return readAll<double>(parent, name, file, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> readInts(hid_t parent, const std::string& name, const std::string& file) {
  return readAll<std::int64_t>(parent, name, file, H5T_NATIVE_INT64);
}

void makeDimensionScale(hid_t parent, const std::string& name) {
  Handle ds = openDataset(parent, name, fileOf(parent));
  if (H5DSset_scale(ds.get(), name.c_str()) < 0) fail(parent, "cannot make " + name + " a dimension scale");
}

void attachDimensionScales(hid_t parent, const std::string& name, const std::vector<std::string>& scales) {
  Handle ds = openDataset(parent, name, fileOf(parent));
  for (std::size_t axis = 0; axis < scales.size(); ++axis) {
    Handle scale = openDataset(parent, scales[axis], fileOf(parent));
    if (H5DSattach_scale(ds.get(), scale.get(), static_cast<unsigned>(axis)) < 0)
      fail(parent,
           "cannot attach dimension scale " + scales[axis] + " to axis " + std::to_string(axis) + " of " + name);
  }
}

void writeIndexScale(hid_t parent, const std::string& name, hsize_t n, std::int64_t first) {
  std::vector<std::int64_t> index(n);
  for (hsize_t i = 0; i < n; ++i) index[i] = first + static_cast<std::int64_t>(i);
  writeInts(parent, name, {n}, index.data(), "1");
  makeDimensionScale(parent, name);
}

void writeComponentScale(hid_t parent) {
  const char* labels[3] = {"x", "y", "z"};
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_ASCII);
  const hsize_t n = 3;
  Handle space(H5Screate_simple(1, &n, nullptr));
  Handle ds = check(H5Dcreate2(parent, "component", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    parent, "cannot create dataset component");
  if (H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, labels) < 0) fail(parent, "cannot write component");
  writeAttribute(ds.get(), "units", std::string("1"));
  ds = Handle();
  makeDimensionScale(parent, "component");
}

AppendableDataset::AppendableDataset(hid_t parent, const std::string& name, std::vector<hsize_t> rowShape,
                                     hid_t memType, const std::string& units)
    : rowShape_(std::move(rowShape)), memType_(memType) {
  std::vector<hsize_t> dims{0}, maxDims{H5S_UNLIMITED}, chunk{1};
  for (hsize_t d : rowShape_) {
    dims.push_back(d);
    maxDims.push_back(d);
    chunk.push_back(d == 0 ? 1 : d);
  }
  // Rows of scalars are small: chunk many of them together.
  if (rowShape_.empty()) chunk[0] = 4096;
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxDims.data()));
  Handle plist(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(plist.get(), static_cast<int>(chunk.size()), chunk.data());
  const hid_t fileType = memType == H5T_NATIVE_DOUBLE ? H5T_IEEE_F64LE : H5T_STD_I64LE;
  dataset_ = check(H5Dcreate2(parent, name.c_str(), fileType, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT),
                   parent, "cannot create dataset " + name);
  writeAttribute(dataset_.get(), "units", units);
}

void AppendableDataset::append(const void* row) {
  std::vector<hsize_t> dims{rows_ + 1}, start{rows_}, count{1};
  for (hsize_t d : rowShape_) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  errno = 0;
  if (H5Dset_extent(dataset_.get(), dims.data()) < 0) fail(dataset_.get(), "cannot extend dataset");
  Handle fileSpace(H5Dget_space(dataset_.get()));
  H5Sselect_hyperslab(fileSpace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle memSpace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  if (H5Dwrite(dataset_.get(), memType_, memSpace.get(), fileSpace.get(), H5P_DEFAULT, row) < 0)
    fail(dataset_.get(), "cannot append to dataset");
  ++rows_;
}

void readRow(hid_t dataset, hsize_t row, hid_t memType, void* out, const std::string& where) {
  Handle fileSpace(H5Dget_space(dataset));
  const int rank = H5Sget_simple_extent_ndims(fileSpace.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(fileSpace.get(), dims.data(), nullptr);
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = row;
  count[0] = 1;
  H5Sselect_hyperslab(fileSpace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle memSpace(H5Screate_simple(rank, count.data(), nullptr));
  if (H5Dread(dataset, memType, memSpace.get(), fileSpace.get(), H5P_DEFAULT, out) < 0)
    throw IoError(where + ": cannot read row " + std::to_string(row) + " (truncated or corrupt?)");
}

}  // namespace fbmr::h5
