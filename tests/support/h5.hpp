#pragma once
// Small readers of result.h5 for tests.
#include <vector>

#include <hdf5.h>

namespace rb::test {

/// Number of rows (first dimension) of a dataset, 0 if it does not exist.
inline hsize_t rows(hid_t file, const char* path) {
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  if (d < 0) return 0;
  hid_t s = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(s, dims, nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return dims[0];
}

/// A whole 2D dataset of doubles (frames x entities), flattened row by row (empty if it does
/// not exist).
inline std::vector<double> read_2d(hid_t file, const char* path) {
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  if (d < 0) return {};
  hid_t s = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(s, dims, nullptr);
  H5Sclose(s);
  std::vector<double> v(rank == 2 ? dims[0] * dims[1] : 0);
  if (!v.empty()) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}

/// A whole 1D dataset of doubles (empty if it does not exist).
inline std::vector<double> read_all(hid_t file, const char* path) {
  std::vector<double> v(rows(file, path));
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  if (d < 0) return {};
  if (!v.empty()) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}

}  // namespace rb::test
