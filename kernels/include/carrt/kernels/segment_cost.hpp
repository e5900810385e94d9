#pragma once
// Edge-cost kernels for straight segments in the plane: every edge cost of the
// 2-D problems goes through these functions.
#include <cmath>
#include <cstddef>
#include <limits>

#include "carrt/kernels/grid.hpp"
#include "carrt/kernels/simd.hpp"

namespace carrt::kernels {

/// Exact line integral of the bilinear, edge-clamped map along the segment
/// a -> b: the segment is split at every grid line it crosses; inside each
/// piece the map restricted to the line is a polynomial of degree <= 2 in the
/// arc length, so Simpson's rule is exact there. O(number of cells crossed).
double line_integral_exact(const Grid2& map, const double a[2], const double b[2]);

/// line_integral_exact for many segments at once, one segment per SIMD lane
/// (lanes walk their own cells; a lane that is done is masked until the batch
/// is done). out[i] = line_integral_exact(map, a_i, b_i) up to rounding.
void line_integral_exact_batch(const Grid2& map, const double* ax, const double* ay,
                               const double* bx, const double* by, std::size_t n, double* out);

/// Reference line integral by the composite midpoint rule with n equal steps
/// (used by tests and benchmarks, not by the planners).
double line_integral_midpoint(const Grid2& map, const double a[2], const double b[2],
                              std::size_t steps);

/// One pass over a grid's values: the largest second differences along rows
/// (fxx) and columns (fyy), the largest cross difference of a cell (fxy), all in
/// value units (not divided by the spacing), and the mean, smallest and largest
/// |value|. The CE ranking step and the edge bound read the map's curvature here.
struct GridCurvature {
  double fxx = 0, fyy = 0, fxy = 0;
  double mean_abs = 0, min_value = 0, max_abs = 0;
};
inline GridCurvature grid_curvature(const Grid2& g) {
  GridCurvature c;
  double sum = 0, lo = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g.rows; ++i)
    for (std::size_t j = 0; j < g.cols; ++j) {
      const double v = g.at(i, j);
      sum += std::abs(v);
      lo = std::fmin(lo, v);
      c.max_abs = std::fmax(c.max_abs, std::abs(v));
      if (j > 0 && j + 1 < g.cols)
        c.fxx = std::fmax(c.fxx, std::abs(g.at(i, j + 1) - 2 * v + g.at(i, j - 1)));
      if (i > 0 && i + 1 < g.rows)
        c.fyy = std::fmax(c.fyy, std::abs(g.at(i + 1, j) - 2 * v + g.at(i - 1, j)));
      if (i + 1 < g.rows && j + 1 < g.cols)
        c.fxy =
            std::fmax(c.fxy, std::abs(g.at(i + 1, j + 1) - g.at(i + 1, j) - g.at(i, j + 1) + v));
    }
  c.mean_abs = sum / static_cast<double>(g.rows * g.cols);
  c.min_value = lo;
  return c;
}

/// A certified lower bound of line_integral_exact, several times cheaper: the
/// midpoint rule with steps of at most `step` minus its worst-case error on this
/// map. Along a line at unit speed the bilinear map g is quadratic inside each
/// cell, with |g''| <= curv_xy (the largest |f_xy| of a cell), and its slope
/// jumps at each grid line it crosses, by at most curv_edge times the cell
/// (curv_edge = max(|f_xx|, |f_yy|) from the grid's second differences). The
/// midpoint rule's Peano kernel is at most s^2/8 on a step of length s and
/// integrates to s^3/24, and a step crosses at most s/h + 1 lines of each
/// family, so a step errs by at most curv_xy s^3/24 + curv_edge s^2 (s + d)/8
/// (d: the cell's diagonal). Choose_Parent and rewiring integrate exactly only
/// the edges this bound cannot rule out (on the shared P1 maps: 0.44-0.52 m
/// steps, a worst error of 1 % of the map's mean value per metre). Threading:
/// immutable after make_integral_edge_bound, so any number of threads may use it.
struct IntegralEdgeBound {
  double step = 0;     // midpoint step (0: not prepared; lower() then gives floor_rate() * length)
  double curv_xy = 0;  // max |f_xy| over the cells
  double curv_edge = 0;  // max(|f_xx|, |f_yy|) over the grid's second differences
  double diagonal = 0;   // a cell's diagonal
  double min_value = 0;  // smallest grid value: the bound is never below floor_rate() * length
  double max_abs = 0;    // largest |grid value|, for the rounding margin
  // The grid's bounds: outside them the edge clamp adds kinks the error does not cover.
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;

  /// A lower bound of line_integral_exact(map, a, b) (without epsilon * length).
  double lower(const Grid2& map, const double a[2], const double b[2]) const;
  /// The midpoint rule's worst error per metre with steps of length s, plus the
  /// rounding margin of the sums (far below 1e-9 of the largest value per metre).
  double error_rate(double s) const {
    return s * s * (curv_xy / 24 + curv_edge / 8) + s * curv_edge * diagonal / 8 + 1e-9 * max_abs;
  }
  /// The bound everywhere: min_value per metre less the rounding margin (the
  /// exact kernel sums its cells' pieces, which can land an ulp below
  /// min_value * length on a constant stretch).
  double floor_rate() const { return min_value - 1e-9 * max_abs; }
  bool contains(double x, double y) const {
    return x >= xmin && x <= xmax && y >= ymin && y <= ymax;
  }
};

/// The share of a map's mean |value| per metre that IntegralEdgeBound's error may
/// reach: a tighter bound takes more lookups, a looser one leaves more edges to
/// integrate exactly.
inline constexpr double kEdgeBoundTolerance = 0.01;

/// The bound's parameters for `map`, its step the longest whose error rate per
/// metre stays within `tolerance` of the map's mean |value| (at least one cell, at
/// most the map's diagonal). O(cells), once per map.
IntegralEdgeBound make_integral_edge_bound(const Grid2& map, double tolerance);

/// Parameters of the mechanical-work criterion (paper eqs. 6-8).
struct MechanicalWorkParams {
  double mass = 9.0;       // kg
  double mu = 0.001;       // rolling friction coefficient
  double rho = 1.22;       // fluid density, kg/m^3
  double area = 0.087;     // frontal area, m^2
  double cd = 0.05;        // drag coefficient
  double speed = 2.0;      // m/s
  double epsilon = 0.01;   // length regulariser, cost per metre
  double max_step = 0.01;  // steps of mechanical_work_segment_sampled (the exact kernel has none)
  static constexpr double kGravity = 9.81;
  double drag_force() const { return 0.5 * rho * area * cd * speed * speed; }
};

/// Mechanical work along a -> b on the height map: the limit, as the steps get
/// finer, of summing over steps of horizontal length ds and rise dh
/// max(0, m g dh + mu m g ds + F_drag sqrt(ds^2 + dh^2)) + epsilon ds,
/// i.e. the integral of the positive part of the energy rate along the segment
/// plus epsilon times its length (paper eq. 6). Computed exactly: inside each
/// cell the height along the line is a quadratic, so the slope is linear and the
/// rate changes sign at most twice; the pieces in between are integrated in
/// closed form. O(number of cells crossed), no steps, no map lookups beyond the
/// cells' corners.
double mechanical_work_segment(const Grid2& height, const MechanicalWorkParams& p,
                               const double a[2], const double b[2]);

/// The stepped reference of mechanical_work_segment (tests and benchmarks only):
/// the segment is cut at the grid lines it crosses, each piece into equal steps
/// of at most p.max_step, and every step's heights are bilinear lookups of the
/// map at its two ends. It approaches mechanical_work_segment from below as
/// max_step shrinks (the positive part does not add over coarse steps).
double mechanical_work_segment_sampled(const Grid2& height, const MechanicalWorkParams& p,
                                       const double a[2], const double b[2]);

/// One step of the mechanical-work criterion with horizontal length ds and
/// height change dh: max(0, m g dh + mu m g ds + F_drag sqrt(ds^2 + dh^2)) + eps ds.
/// The one definition shared by the segment kernel, the rollouts and the CE
/// polylines; T = double or simd::Batch (one step per lane), ds = D is scalar or T.
template <class T, class D>
T mechanical_work_step(const MechanicalWorkParams& p, D ds, T dh) {
  using namespace simd;
  const double mg = p.mass * MechanicalWorkParams::kGravity;
  const T de = dh * mg + ds * (p.mu * mg) + vsqrt(dh * dh + ds * ds) * p.drag_force();
  return vmax(de, T(0.0)) + ds * p.epsilon;
}

}  // namespace carrt::kernels
