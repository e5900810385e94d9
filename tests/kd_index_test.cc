// Every KD-index query type against brute force, on fixed-seed random points.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "carrt/kernels/rng.hpp"
#include "carrt/spatial/kd_index.hpp"

namespace carrt::spatial {
namespace {

template <int D>
double dist2(const std::array<double, D>& a, const double* q) {
  double s = 0;
  for (int k = 0; k < D; ++k) s += (a[k] - q[k]) * (a[k] - q[k]);
  return s;
}

template <int D>
void check_against_brute_force(std::uint64_t seed) {
  kernels::Rng rng(seed);
  std::vector<std::array<double, D>> pts;
  pts.reserve(3000);
  KdIndex<D> index(pts);
  std::vector<std::uint32_t> members;
  std::vector<std::uint32_t> out;
  for (int step = 0; step < 3000; ++step) {
    std::array<double, D> p;
    for (auto& x : p) x = rng.uniform(-1, 1);
    pts.push_back(p);
    // Index only every other arena point, as T indexes a subset of T_e.
    if (step % 2 == 0) {
      index.insert(static_cast<std::uint32_t>(step));
      members.push_back(static_cast<std::uint32_t>(step));
    }
    if (members.empty() || step % 97 != 0) continue;
    for (int qn = 0; qn < 10; ++qn) {
      double q[D];
      for (auto& x : q) x = rng.uniform(-1.2, 1.2);
      // nearest
      const auto best = *std::min_element(members.begin(), members.end(), [&](auto a, auto b) {
        return dist2<D>(pts[a], q) < dist2<D>(pts[b], q);
      });
      EXPECT_DOUBLE_EQ(dist2<D>(pts[index.nearest(q)], q), dist2<D>(pts[best], q));
      // radius
      const double r = 0.35;
      std::vector<std::uint32_t> expected;
      for (auto m : members)
        if (dist2<D>(pts[m], q) < r * r) expected.push_back(m);
      index.radius(q, r, out);
      std::vector<std::uint32_t> got = out;
      std::sort(got.begin(), got.end());
      std::sort(expected.begin(), expected.end());
      EXPECT_EQ(got, expected);
      for (std::size_t i = 1; i < out.size(); ++i)
        EXPECT_LE(dist2<D>(pts[out[i - 1]], q), dist2<D>(pts[out[i]], q));
      // k nearest
      const std::size_t k = 7;
      std::vector<std::uint32_t> sorted = members;
      std::sort(sorted.begin(), sorted.end(), [&](auto a, auto b) { return dist2<D>(pts[a], q) < dist2<D>(pts[b], q); });
      sorted.resize(std::min(k, sorted.size()));
      index.knn(q, k, out);
      ASSERT_EQ(out.size(), sorted.size());
      for (std::size_t i = 0; i < out.size(); ++i)
        EXPECT_DOUBLE_EQ(dist2<D>(pts[out[i]], q), dist2<D>(pts[sorted[i]], q));
    }
  }
}

TEST(KdIndex, MatchesBruteForce2d) { check_against_brute_force<2>(1); }
TEST(KdIndex, MatchesBruteForce5d) { check_against_brute_force<5>(2); }
TEST(KdIndex, MatchesBruteForce10d) { check_against_brute_force<10>(3); }

}  // namespace
}  // namespace carrt::spatial
