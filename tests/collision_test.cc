// Exact segment tests against dense point sampling, with fixed seeds.
#include <gtest/gtest.h>

#include "carrt/kernels/rng.hpp"
#include "carrt/spatial/collision2d.hpp"

namespace carrt::spatial {
namespace {

template <class Shape, class PointIn, class SegHit>
void compare_with_sampling(const Shape& shape, PointIn point_in, SegHit seg_hit) {
  kernels::Rng rng(42);
  int sampled_hits = 0, grazes = 0;
  for (int t = 0; t < 4000; ++t) {
    const double a[2] = {rng.uniform(-5, 5), rng.uniform(-5, 5)};
    const double b[2] = {rng.uniform(-5, 5), rng.uniform(-5, 5)};
    bool sampled = false;
    for (int k = 0; k <= 4000 && !sampled; ++k) {
      const double u = k / 4000.0;
      sampled = point_in(shape, a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]));
    }
    const bool exact = seg_hit(shape, a, b);
    if (sampled) {
      ++sampled_hits;
      EXPECT_TRUE(exact) << "sampling found a hit the exact test missed, segment " << t;
    } else if (exact) {
      ++grazes;  // a hit shorter than the sampling step
    }
  }
  EXPECT_GT(sampled_hits, 200);
  EXPECT_LT(grazes, 20);
}

TEST(Collision2d, SegmentBoxMatchesSampling) {
  const Box2 box{{-1.0, -0.5}, {2.0, 1.5}};
  compare_with_sampling(box, point_in_box, segment_hits_box);
}

TEST(Collision2d, SegmentCircleMatchesSampling) {
  const Circle2 c{{0.5, -1.0}, 1.3};
  compare_with_sampling(c, point_in_circle, segment_hits_circle);
}

TEST(Collision2d, DegenerateSegments) {
  const Box2 box{{0, 0}, {1, 1}};
  const double in[2] = {0.5, 0.5}, out[2] = {2, 2}, edge[2] = {1, 0.5};
  EXPECT_TRUE(segment_hits_box(box, in, in));
  EXPECT_FALSE(segment_hits_box(box, out, out));
  EXPECT_TRUE(segment_hits_box(box, edge, out));  // closed box: touching counts
  const double v0[2] = {0.5, -1}, v1[2] = {0.5, 2};
  EXPECT_TRUE(segment_hits_box(box, v0, v1));  // vertical line through the box
  const double h0[2] = {-1, 1.5}, h1[2] = {3, 1.5};
  EXPECT_FALSE(segment_hits_box(box, h0, h1));
}

TEST(Collision2d, ObstacleSet) {
  Obstacles2 o;
  o.boxes.push_back({{0, 0}, {1, 1}});
  o.circles.push_back({{5, 5}, 1});
  EXPECT_TRUE(o.contains(0.5, 0.5));
  EXPECT_TRUE(o.contains(5.5, 5.5));
  EXPECT_FALSE(o.contains(3, 3));
  const double a[2] = {3, 3}, b[2] = {6, 6}, c[2] = {3, 0};
  EXPECT_TRUE(o.segment_hits(a, b));
  EXPECT_FALSE(o.segment_hits(a, c));
}

}  // namespace
}  // namespace carrt::spatial
