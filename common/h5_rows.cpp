#include "common/h5_rows.h"

#include "common/errors.h"

namespace fbmr::h5 {
namespace {

// The dataset's path in its file, e.g. /checkpoint/coupling/gas/momentum (for messages).
std::string pathOf(hid_t parent, const std::string& name) {
  char group[512] = "";
  H5Iget_name(parent, group, sizeof group);
  const std::string prefix = group;
  return (prefix.empty() || prefix.back() != '/' ? prefix + "/" : prefix) + name;
}

void checkShape(hid_t parent, const std::string& name, const std::vector<hsize_t>& want, const std::string& file) {
  if (!exists(parent, name)) throw IoError(file + ": missing dataset '" + pathOf(parent, name) + "'");
  const std::vector<hsize_t> shape = shapeOf(parent, name, file);
  if (shape == want) return;
  std::string wanted, got;
  for (const hsize_t d : want) wanted += (wanted.empty() ? "" : ", ") + std::to_string(d);
  for (const hsize_t d : shape) got += (got.empty() ? "" : ", ") + std::to_string(d);
  throw IoError(file + ": dataset '" + pathOf(parent, name) + "' has shape (" + got + "), expected (" + wanted + ")");
}

}  // namespace

void writeRows3(hid_t parent, const std::string& name, std::span<const double> x, std::span<const double> y,
                std::span<const double> z, const std::string& units) {
  const std::size_t n = x.size();
  std::vector<double> rows(3 * n);
  for (std::size_t i = 0; i < n; ++i) rows[3 * i] = x[i], rows[3 * i + 1] = y[i], rows[3 * i + 2] = z[i];
  writeDoubles(parent, name, {n, 3}, rows.data(), units);
}

void readRows3(hid_t parent, const std::string& name, std::size_t n, const std::string& file, std::vector<double>& x,
               std::vector<double>& y, std::vector<double>& z) {
  checkShape(parent, name, {n, 3}, file);
  const std::vector<double> rows = readDoubles(parent, name, file);
  x.resize(n), y.resize(n), z.resize(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = rows[3 * i], y[i] = rows[3 * i + 1], z[i] = rows[3 * i + 2];
}

std::vector<double> readRows(hid_t parent, const std::string& name, std::size_t n, const std::string& file) {
  checkShape(parent, name, {n}, file);
  return readDoubles(parent, name, file);
}

}  // namespace fbmr::h5
