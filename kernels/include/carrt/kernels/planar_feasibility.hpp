#pragma once
// Point feasibility in the plane (bounds, boxes, discs) as flat arrays, generic
// over scalar and batch, for the rollout and polyline kernels. kernels/ knows no
// scene types: the engine fills this from the scenario's obstacles.
#include <vector>

#include "carrt/kernels/simd.hpp"

namespace carrt::kernels {

/// Threading: immutable once filled; safe for concurrent readers.
struct PlanarFeasibility {
  double lo[2] = {0, 0};
  double hi[2] = {0, 0};
  std::vector<double> box_x0, box_x1, box_y0, box_y1;  // closed boxes
  std::vector<double> disc_x, disc_y, disc_r2;         // closed discs

  /// True (per lane) where (x, y) is inside the bounds and outside every obstacle.
  /// `&` on purpose, also for scalar bools: the one expression serves xsimd
  /// masks, and the scalar reference must evaluate what the lanes evaluate.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wbitwise-instead-of-logical"
#endif
  template <class T>
  auto free(T x, T y) const {
    auto ok = (x >= lo[0]) & (x <= hi[0]) & (y >= lo[1]) & (y <= hi[1]);
    for (std::size_t i = 0; i < box_x0.size(); ++i)
      ok = ok & !((x >= box_x0[i]) & (x <= box_x1[i]) & (y >= box_y0[i]) & (y <= box_y1[i]));
    for (std::size_t i = 0; i < disc_x.size(); ++i) {
      const T dx = x - disc_x[i], dy = y - disc_y[i];
      ok = ok & !(dx * dx + dy * dy <= disc_r2[i]);
    }
    return ok;
  }
#if defined(__clang__)
#pragma clang diagnostic pop
#endif
};

}  // namespace carrt::kernels
