#pragma once
// The planner's point index: nearest / k-nearest / radius search over a subset
// of a node arena's points, growing one point at a time, without copying them.
#include "carrt/spatial/brute_force_index.hpp"
#include "carrt/spatial/dynamic_index.hpp"
#include "carrt/spatial/forest_index.hpp"
#include "carrt/spatial/rebuild_index.hpp"

namespace carrt::spatial {

/// The variant with the cheapest whole planner run in bench/kdtree_bench.cc
/// (BM_PlannerRun: insert, then one nearest and one Near-radius query per
/// point). At n = 1e5 ForestIndex beat nanoflann's dynamic adaptor in d = 2,
/// 5 and 10, and the single rebuilt tree lost badly in the plane, where its
/// Theta(n) tail costs more than the tree (numbers in the benchmark's header).
template <int D>
using KdIndex = ForestIndex<D>;

}  // namespace carrt::spatial
