#pragma once
// A regular 2-D grid of samples with bilinear interpolation and edge clamping.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace carrt::kernels {

/// Regular grid over [xmin,xmax]x[ymin,ymax]; value(i,j) sits at
/// x = xmin + j*hx, y = ymin + i*hy (row 0 is y = ymin). Queries outside the
/// bounds clamp to the edge. Threading: immutable after construction, so any
/// number of threads may read it concurrently.
struct Grid2 {
  std::size_t rows = 0;
  std::size_t cols = 0;
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  std::vector<double> values;  // row-major, rows*cols

  double hx() const { return (xmax - xmin) / static_cast<double>(cols - 1); }
  double hy() const { return (ymax - ymin) / static_cast<double>(rows - 1); }
  double at(std::size_t i, std::size_t j) const { return values[i * cols + j]; }
  double min_value() const { return *std::min_element(values.begin(), values.end()); }
  double max_value() const { return *std::max_element(values.begin(), values.end()); }

  /// Bilinear value at (x, y), clamped to the grid. O(1).
  double sample(double x, double y) const {
    const double gx = std::clamp((x - xmin) / hx(), 0.0, static_cast<double>(cols - 1));
    const double gy = std::clamp((y - ymin) / hy(), 0.0, static_cast<double>(rows - 1));
    std::size_t j = std::min(static_cast<std::size_t>(gx), cols - 2);
    std::size_t i = std::min(static_cast<std::size_t>(gy), rows - 2);
    const double fx = gx - static_cast<double>(j);
    const double fy = gy - static_cast<double>(i);
    const double* r0 = &values[i * cols + j];
    const double* r1 = r0 + cols;
    const double a = r0[0] + fx * (r0[1] - r0[0]);
    const double b = r1[0] + fx * (r1[1] - r1[0]);
    return a + fy * (b - a);
  }
};

}  // namespace carrt::kernels
