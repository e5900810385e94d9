#pragma once
// A regular 2-D grid of samples with bilinear interpolation and edge clamping.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>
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

/// A ranking copy of a Grid2 for the CE samples' costs: each 64-bit word holds a
/// value and its right-hand neighbour in single precision, so a batch bilinear
/// lookup takes two gathers instead of four (the CE waypoint polylines in
/// 0.52-0.71x the time on AVX-512, docs/performance.md). The values are scaled
/// by a power of two that brings the largest |value| below 1, so nothing
/// overflows; a lookup differs from Grid2's by at most 2^-23 of the largest
/// |value| (plus underflow below 2^-126 of it). Never used for a cost the
/// planner reports.
/// Threading: immutable after construction, so any number of threads may read it.
struct PairGrid2 {
  std::size_t rows = 0;
  std::size_t cols = 0;
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  double unscale = 1.0;  // multiply a lookup by this to get map units
  std::vector<std::uint64_t>
      pairs;  // row-major; (value(i,j), value(i,j+1)), the last column repeated
  explicit PairGrid2(const Grid2& g);
};

/// The grid the CE ranking reads: the pair copy where lanes gather, the map
/// itself on the x86-64 baseline, whose ranking runs scalar (decoding the
/// pairs there made BM_Polyline_Scalar 12 % slower, docs/performance.md).
using RankGrid2 = std::conditional_t<simd::kGathersPay, PairGrid2, Grid2>;
template <class R = RankGrid2>  // a template, so the branch not taken is not compiled
std::shared_ptr<const R> make_rank_grid(const std::shared_ptr<const Grid2>& g) {
  if constexpr (std::is_same_v<R, Grid2>)
    return g;
  else
    return std::make_shared<const R>(*g);
}

namespace detail {
/// The cell of (x, y) clamped to the grid, as its lower-left value's index and
/// the local coordinates fx, fy in [0, 1]; shared by both grid forms.
template <class G, class T>
auto bilinear_cell(const G& g, T x, T y, T& fx, T& fy) {
  using namespace simd;
  const double inv_hx = static_cast<double>(g.cols - 1) / (g.xmax - g.xmin);
  const double inv_hy = static_cast<double>(g.rows - 1) / (g.ymax - g.ymin);
  const T gx = vmin(vmax((x - g.xmin) * inv_hx, T(0.0)), T(static_cast<double>(g.cols - 1)));
  const T gy = vmin(vmax((y - g.ymin) * inv_hy, T(0.0)), T(static_cast<double>(g.rows - 1)));
  const T fj = vmin(vfloor(gx), T(static_cast<double>(g.cols - 2)));
  const T fi = vmin(vfloor(gy), T(static_cast<double>(g.rows - 2)));
  fx = gx - fj;
  fy = gy - fi;
  return to_index(fi) * static_cast<std::int64_t>(g.cols) + to_index(fj);
}
}  // namespace detail

/// Bilinear, edge-clamped value of `g` at (x, y) for T = double or simd::Batch
/// (one point per lane, values fetched with gathers). Both forms run the same
/// arithmetic, so they agree to the last bit where the compiler keeps the order.
template <class T>
T bilinear(const Grid2& g, T x, T y) {
  using namespace simd;
  T fx, fy;
  const auto idx = detail::bilinear_cell(g, x, y, fx, fy);
  const auto cols = static_cast<std::int64_t>(g.cols);
  const double* v = g.values.data();
  const T v00 = gather(v, idx), v01 = gather(v, idx + 1);
  const T v10 = gather(v, idx + cols), v11 = gather(v, idx + cols + 1);
  const T a = v00 + fx * (v01 - v00);
  const T b = v10 + fx * (v11 - v10);
  return a + fy * (b - a);
}

/// The same lookup on the ranking copy: two gathers of value pairs.
template <class T>
T bilinear(const PairGrid2& g, T x, T y) {
  using namespace simd;
  T fx, fy;
  const auto idx = detail::bilinear_cell(g, x, y, fx, fy);
  T v00, v01, v10, v11;
  gather_pair(g.pairs.data(), idx, v00, v01);
  gather_pair(g.pairs.data(), idx + static_cast<std::int64_t>(g.cols), v10, v11);
  const T a = v00 + fx * (v01 - v00);
  const T b = v10 + fx * (v11 - v10);
  return (a + fy * (b - a)) * g.unscale;
}

inline double Grid2::sample(double x, double y) const { return bilinear(*this, x, y); }

inline PairGrid2::PairGrid2(const Grid2& g)
    : rows(g.rows), cols(g.cols), xmin(g.xmin), xmax(g.xmax), ymin(g.ymin), ymax(g.ymax) {
  double largest = 0.0;
  for (const double v : g.values) largest = std::max(largest, std::abs(v));
  int exponent = 0;
  std::frexp(largest, &exponent);  // largest = m 2^exponent, m in [0.5, 1)
  const double scale = std::ldexp(1.0, -exponent);
  unscale = std::ldexp(1.0, exponent);
  pairs.resize(rows * cols);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) {
      const auto lo = static_cast<float>(g.at(i, j) * scale);
      const auto hi = static_cast<float>(g.at(i, std::min(j + 1, cols - 1)) * scale);
      std::uint32_t lo_bits, hi_bits;
      std::memcpy(&lo_bits, &lo, sizeof lo);
      std::memcpy(&hi_bits, &hi, sizeof hi);
      pairs[i * cols + j] = lo_bits | (static_cast<std::uint64_t>(hi_bits) << 32);
    }
}

}  // namespace carrt::kernels
