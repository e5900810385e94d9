#pragma once
// Point feasibility in the plane (bounds, boxes, discs) as flat arrays, generic
// over scalar and batch, for the rollout and polyline kernels. kernels/ knows no
// scene types: the engine fills this from the scenario's obstacles.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "carrt/kernels/cell_lists.hpp"
#include "carrt/kernels/simd.hpp"

namespace carrt::kernels {

/// Threading: immutable once filled (and indexed); safe for concurrent readers.
struct PlanarFeasibility {
  double lo[2] = {0, 0};
  double hi[2] = {0, 0};
  std::vector<double> box_x0, box_x1, box_y0, box_y1;  // closed boxes
  std::vector<double> disc_x, disc_y, disc_r2;         // closed discs
  /// Filled by build_index(); inactive (every obstacle is tested) until then.
  CellLists2 index;  // item ids: < box_x0.size(): a box, else a disc

  /// Where the index starts to pay: each lane looks up its own cell in scalar
  /// code, against one SIMD pass over all obstacles for all lanes, so the wider
  /// the batch, the more obstacles the scan can afford. kernels_bench
  /// (BM_RolloutObstacles_*) measured the crossover near 80 obstacles with 8
  /// lanes (AVX-512) and near 32 with 2 (SSE2).
  static constexpr std::size_t kIndexFrom =
      simd::kLanes * 10 > CellLists2::kGridFrom ? simd::kLanes * 10 : CellLists2::kGridFrom;

  /// Lists the obstacles in grid cells (CellLists2; from `from` obstacles up),
  /// so that free() tests only those of each point's cell. Call after filling
  /// the arrays, and again after changing them. The answers do not change: a
  /// point in an obstacle lies in a cell the obstacle is listed in.
  void build_index(std::size_t from = kIndexFrom) {
    std::vector<CellLists2::Bounds> bounds;
    bounds.reserve(box_x0.size() + disc_x.size());
    for (std::size_t i = 0; i < box_x0.size(); ++i)
      bounds.push_back({box_x0[i], box_x1[i], box_y0[i], box_y1[i]});
    for (std::size_t i = 0; i < disc_x.size(); ++i)
      bounds.push_back(padded_disc_bounds(disc_x[i], disc_y[i], std::sqrt(disc_r2[i])));
    index = CellLists2(bounds, from);
  }

  /// True (per lane) where (x, y) is inside the bounds and outside every obstacle.
  /// `&` on purpose, also for scalar bools: the one expression serves xsimd
  /// masks, and the scalar reference must evaluate what the lanes evaluate.
  /// With the index, each lane looks up its own cell in scalar code (lanes
  /// rarely share one).
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wbitwise-instead-of-logical"
#endif
  template <class T>
  auto free(T x, T y) const {
    return index.active() ? free_as<true>(x, y) : free_as<false>(x, y);
  }
  /// free() with the index choice taken by the caller (kIndexed must be
  /// index.active()), so that a kernel branches once per call, not per step: the
  /// rollout kernel takes it once per batch.
  template <bool kIndexed, class T>
  auto free_as(T x, T y) const {
    auto ok = (x >= lo[0]) & (x <= hi[0]) & (y >= lo[1]) & (y <= hi[1]);
    if constexpr (kIndexed) {
      return ok & !hits_indexed(x, y);
    } else {
      for (std::size_t i = 0; i < box_x0.size(); ++i)
        ok = ok & !((x >= box_x0[i]) & (x <= box_x1[i]) & (y >= box_y0[i]) & (y <= box_y1[i]));
      for (std::size_t i = 0; i < disc_x.size(); ++i) {
        const T dx = x - disc_x[i], dy = y - disc_y[i];
        ok = ok & !(dx * dx + dy * dy <= disc_r2[i]);
      }
      return ok;
    }
  }
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

 private:
  /// Whether (x, y) is in one of the obstacles listed in its cell (index active).
  bool hits_indexed(double x, double y) const {
    if (!index.covers(x, y)) return false;
    for (const std::uint32_t id : index.items_at(x, y)) {
      if (id < box_x0.size()) {
        if (x >= box_x0[id] && x <= box_x1[id] && y >= box_y0[id] && y <= box_y1[id]) return true;
      } else {
        const std::size_t d = id - box_x0.size();
        const double dx = x - disc_x[d], dy = y - disc_y[d];
        if (dx * dx + dy * dy <= disc_r2[d]) return true;
      }
    }
    return false;
  }
  simd::Mask hits_indexed(const simd::Batch& x, const simd::Batch& y) const {
    alignas(64) std::array<double, simd::kLanes> xs{}, ys{}, hit{};
    simd::store(x, xs.data());
    simd::store(y, ys.data());
    for (std::size_t l = 0; l < simd::kLanes; ++l) hit[l] = hits_indexed(xs[l], ys[l]) ? 1.0 : 0.0;
    return simd::load(hit.data()) != simd::Batch(0.0);
  }
};

}  // namespace carrt::kernels
