// Per-row datasets of a checkpoint or state file (docs/formats.md): a field with one value per
// row (N) or one 3-vector per row (N, 3, rows x, y, z), read back with the shape checked, so that
// a file of another grid or particle count is one IoError naming the file and the dataset.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "common/h5.h"

namespace fbmr::h5 {

// (N, 3) from three columns of N values each.
void writeRows3(hid_t parent, const std::string& name, std::span<const double> x, std::span<const double> y,
                std::span<const double> z, const std::string& units);
// An (n, 3) dataset into three columns (resized to n).
void readRows3(hid_t parent, const std::string& name, std::size_t n, const std::string& file, std::vector<double>& x,
               std::vector<double>& y, std::vector<double>& z);
// An (n) dataset.
std::vector<double> readRows(hid_t parent, const std::string& name, std::size_t n, const std::string& file);

}  // namespace fbmr::h5
