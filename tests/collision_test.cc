// Exact segment tests against dense point sampling, with fixed seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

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

// The grid broad phase against Obstacles2's linear scan, on random scenes of
// boxes and discs (fixed seeds): random points and segments, long ones across
// the scene, axis-parallel and nearly vertical ones, zero-length ones, and ones
// that end exactly on a box's edge or corner.
void expect_same_answers(const Obstacles2& o, std::uint64_t seed, double extent) {
  const ObstacleIndex2 index(o);
  kernels::Rng rng(seed);
  int hits = 0, misses = 0;
  const auto check = [&](const double a[2], const double b[2]) {
    const bool want = o.segment_hits(a, b);
    ASSERT_EQ(index.segment_hits(a, b), want)
        << a[0] << "," << a[1] << " -> " << b[0] << "," << b[1];
    (want ? hits : misses) += 1;
  };
  for (int t = 0; t < 3000; ++t) {
    const double x = rng.uniform(-extent, extent), y = rng.uniform(-extent, extent);
    ASSERT_EQ(index.contains(x, y), o.contains(x, y)) << x << "," << y;
    const double len = t % 3 == 0 ? 2 * extent : rng.uniform(0, 0.2 * extent);
    const double dir = rng.uniform(0, 6.283185307179586);
    const double a[2] = {x, y}, b[2] = {x + len * std::cos(dir), y + len * std::sin(dir)};
    check(a, b);
    const double v[2] = {x + 1e-7 * len, y + len};  // nearly vertical
    check(a, v);
    const double h[2] = {x + len, y};  // axis-parallel
    check(a, h);
    check(a, a);  // a point
  }
  for (const auto& c : o.circles) {  // on the rim, where a disc's box is tight
    for (int k = 0; k < 8; ++k) {
      const double ang = 0.7853981633974483 * k;
      const double rim[2] = {c.center[0] + c.radius * std::cos(ang),
                             c.center[1] + c.radius * std::sin(ang)};
      ASSERT_EQ(index.contains(rim[0], rim[1]), o.contains(rim[0], rim[1]))
          << rim[0] << "," << rim[1];
      const double out[2] = {rim[0] + c.radius * std::cos(ang), rim[1] + c.radius * std::sin(ang)};
      check(out, rim);
    }
  }
  for (const auto& bx : o.boxes) {  // ending on an edge and on a corner
    const double edge[2] = {bx.max[0], 0.5 * (bx.min[1] + bx.max[1])},
                 corner[2] = {bx.min[0], bx.min[1]};
    const double out[2] = {bx.max[0] + extent, bx.max[1] + 0.3 * extent};
    check(edge, out);
    check(out, corner);
    ASSERT_EQ(index.contains(corner[0], corner[1]), o.contains(corner[0], corner[1]));
  }
  if (!o.empty()) {
    EXPECT_GT(hits, 100);
  }
  EXPECT_GT(misses, 100);
}

Obstacles2 random_scene(std::uint64_t seed, std::size_t n, double extent, double size) {
  kernels::Rng rng(seed);
  Obstacles2 o;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = rng.uniform(-extent, extent), y = rng.uniform(-extent, extent);
    const double r = rng.uniform(0.1, 1.0) * size;
    if (k % 2 == 0)
      o.boxes.push_back({{x - r, y - 0.5 * r}, {x + r, y + 0.5 * r}});
    else
      o.circles.push_back({{x, y}, r});
  }
  return o;
}

TEST(ObstacleIndex2, SameAnswersAsTheLinearScan) {
  for (const std::size_t n : {0u, 5u, 31u, 32u, 200u, 3000u})
    expect_same_answers(random_scene(n + 1, n, 10.0, n > 100 ? 0.3 : 2.0), 7 + n, 12.0);
}

TEST(ObstacleIndex2, SameAnswersAtOtherScalesAndShapes) {
  expect_same_answers(random_scene(3, 500, 1e-6, 1e-8), 4, 1.2e-6);  // a micrometre scene
  expect_same_answers(random_scene(5, 500, 1e9, 3e7), 6, 1.2e9);     // a huge one
  Obstacles2 strip = random_scene(9, 400, 10.0, 0.05);               // a thin strip of obstacles
  for (auto& b : strip.boxes) {
    b.min[1] = 0.0;
    b.max[1] = 1e-3;
  }
  for (auto& c : strip.circles) c.center[1] = 0.0;
  expect_same_answers(strip, 10, 11.0);
  // Large overlapping obstacles (every one spans most cells): scanned linearly.
  expect_same_answers(random_scene(11, 300, 1.0, 5.0), 12, 6.0);
}

}  // namespace
}  // namespace carrt::spatial
