#pragma once
// Least-squares fits used by the tests.
#include <cstddef>
#include <vector>

namespace rb::test {

/// Slope dy/dx of the least-squares line through (x[k], y[k]).
inline double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k] / n;
    my += y[k] / n;
  }
  double num = 0, den = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    num += (x[k] - mx) * (y[k] - my);
    den += (x[k] - mx) * (x[k] - mx);
  }
  return num / den;
}

}  // namespace rb::test
