#pragma once
// A regular 2-D grid of samples with bilinear interpolation and edge clamping.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "carrt/kernels/simd.hpp"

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
  double sample(double x, double y) const;
};

/// Length of (dx, dy). Not std::hypot: glibc's hypot (careful about overflow
/// and last-bit rounding) was 8 % of a two-thread CARRT* solve's CPU time;
/// scenario coordinates are bounded by 1e15 (the loader's limit), so the
/// squares cannot overflow.
inline double planar_length(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

/// Bilinear, edge-clamped value of `g` at (x, y) for T = double or simd::Batch
/// (one point per lane, values fetched with gathers). Both forms run the same
/// arithmetic, so they agree to the last bit where the compiler keeps the order.
template <class T>
T bilinear(const Grid2& g, T x, T y) {
  using namespace simd;
  const double inv_hx = static_cast<double>(g.cols - 1) / (g.xmax - g.xmin);
  const double inv_hy = static_cast<double>(g.rows - 1) / (g.ymax - g.ymin);
  const T gx = vmin(vmax((x - g.xmin) * inv_hx, T(0.0)), T(static_cast<double>(g.cols - 1)));
  const T gy = vmin(vmax((y - g.ymin) * inv_hy, T(0.0)), T(static_cast<double>(g.rows - 1)));
  const T fj = vmin(vfloor(gx), T(static_cast<double>(g.cols - 2)));
  const T fi = vmin(vfloor(gy), T(static_cast<double>(g.rows - 2)));
  const T fx = gx - fj, fy = gy - fi;
  const auto cols = static_cast<std::int64_t>(g.cols);
  const auto idx = to_index(fi) * cols + to_index(fj);
  const double* v = g.values.data();
  const T v00 = gather(v, idx), v01 = gather(v, idx + 1);
  const T v10 = gather(v, idx + cols), v11 = gather(v, idx + cols + 1);
  const T a = v00 + fx * (v01 - v00);
  const T b = v10 + fx * (v11 - v10);
  return a + fy * (b - a);
}

inline double Grid2::sample(double x, double y) const { return bilinear(*this, x, y); }

}  // namespace carrt::kernels
