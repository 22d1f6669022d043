// Checkpoint groups in tests: a component saved into a scratch HDF5 file, restored from it, and
// everything numeric the file holds (datasets and attributes, by path) for bit-for-bit comparison.
#pragma once

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "common/h5.h"

namespace fbmr::h5test {

inline std::string scratchH5(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("fbmr_" + std::to_string(::getpid()) + "_" + name + ".h5"))
      .string();
}

// Creates PATH with one group `part` and lets save write into it.
inline void saveGroup(const std::string& path, const std::function<void(hid_t)>& save) {
  h5::Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  h5::writeAttribute(file.get(), "complete", std::int64_t{1});  // (what h5::openForReading asks of a file)
  h5::Handle group = h5::createGroup(file.get(), "part");
  save(group.get());
}

inline void restoreGroup(const std::string& path, const std::function<void(hid_t, const std::string&)>& restore) {
  h5::Handle file = h5::openForReading(path);
  h5::Handle group = h5::openGroup(file.get(), "part", path);
  restore(group.get(), path);
}

using NumericContents = std::map<std::string, std::vector<double>>;

namespace detail {

inline herr_t collectAttribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  h5::Handle attribute(H5Aopen(object, name, H5P_DEFAULT));
  h5::Handle type(H5Aget_type(attribute.get()));
  const H5T_class_t kind = H5Tget_class(type.get());
  if (kind != H5T_FLOAT && kind != H5T_INTEGER) return 0;  // (names, units, dimension lists)
  h5::Handle space(H5Aget_space(attribute.get()));
  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())));
  H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, values.data());
  auto& out = *static_cast<std::pair<std::string, NumericContents*>*>(data);
  (*out.second)[out.first + "@" + name] = values;
  return 0;
}

inline void collect(hid_t group, const std::string& prefix, NumericContents& out) {
  std::pair<std::string, NumericContents*> where{prefix, &out};
  H5Aiterate2(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collectAttribute, &where);
  for (const std::string& name : h5::childNames(group)) {
    h5::Handle object(H5Oopen(group, name.c_str(), H5P_DEFAULT));
    if (H5Iget_type(object.get()) == H5I_GROUP) {
      collect(object.get(), prefix + name + "/", out);
      continue;
    }
    h5::Handle type(H5Dget_type(object.get()));
    const H5T_class_t kind = H5Tget_class(type.get());
    if (kind != H5T_FLOAT && kind != H5T_INTEGER) continue;
    h5::Handle space(H5Dget_space(object.get()));
    std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())));
    if (!values.empty()) H5Dread(object.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    out[prefix + name] = values;
    std::pair<std::string, NumericContents*> at{prefix + name, &out};
    H5Aiterate2(object.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collectAttribute, &at);
  }
}

}  // namespace detail

// Every numeric dataset and attribute below the group `part` of PATH, as doubles.
inline NumericContents numericContents(const std::string& path) {
  h5::Handle file = h5::openForReading(path);
  h5::Handle group = h5::openGroup(file.get(), "part", path);
  NumericContents out;
  detail::collect(group.get(), "", out);
  return out;
}

// Bit for bit (NaN equal to NaN), the same paths.
inline bool sameBits(const NumericContents& a, const NumericContents& b) {
  if (a.size() != b.size()) return false;
  for (const auto& [name, values] : a) {
    const auto it = b.find(name);
    if (it == b.end() || it->second.size() != values.size()) return false;
    for (std::size_t k = 0; k < values.size(); ++k)
      if (std::memcmp(&values[k], &it->second[k], sizeof(double)) != 0) return false;
  }
  return true;
}

}  // namespace fbmr::h5test
