// Every point index (brute force, nanoflann's dynamic tree, the rebuilt static
// tree under two tail policies) against an independent brute force, for every
// query type, in the dimensions the planners use, on fixed-seed random points.
#include "carrt/spatial/kd_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>
#include <tuple>
#include <vector>

#include "carrt/kernels/rng.hpp"

namespace carrt::spatial {
namespace {

template <std::size_t D>
double dist2(const std::array<double, D>& a, const double* q) {
  double s = 0;
  for (std::size_t k = 0; k < D; ++k) s += (q[k] - a[k]) * (q[k] - a[k]);
  return s;
}

template <class Index>
class PointIndexTest : public ::testing::Test {
 protected:
  static constexpr std::size_t kDim = std::tuple_size_v<typename Index::Point>;
  using Point = typename Index::Point;

  /// The members ordered by (distance, id): the order every radius result must have.
  std::vector<std::uint32_t> by_distance(const std::vector<std::uint32_t>& members,
                                         const double* q) const {
    std::vector<std::uint32_t> sorted = members;
    std::sort(sorted.begin(), sorted.end(), [&](std::uint32_t a, std::uint32_t b) {
      const double da = dist2<kDim>(pts_[a], q), db = dist2<kDim>(pts_[b], q);
      return da < db || (da == db && a < b);
    });
    return sorted;
  }

  void check_queries(const Index& index, const std::vector<std::uint32_t>& members, const double* q,
                     double r) {
    std::vector<std::uint32_t> out;
    const std::vector<std::uint32_t> sorted = by_distance(members, q);
    const auto is_member = [&](std::uint32_t id) {
      return std::find(members.begin(), members.end(), id) != members.end();
    };

    // Nearest: ties may resolve to any of the closest ids, so compare distances.
    const std::uint32_t got_nearest = index.nearest(q);
    EXPECT_TRUE(is_member(got_nearest));
    EXPECT_EQ(dist2<kDim>(pts_[got_nearest], q), dist2<kDim>(pts_[sorted[0]], q));

    // Radius: the exact id sequence, since its order is part of the contract.
    std::vector<std::uint32_t> expected;
    for (const auto m : sorted)
      if (dist2<kDim>(pts_[m], q) < r * r) expected.push_back(m);
    index.radius(q, r, out);
    EXPECT_EQ(out, expected);

    // k nearest: the distances match; the ids are distinct members in (distance, id) order.
    for (const std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{40}}) {
      index.knn(q, k, out);
      ASSERT_EQ(out.size(), std::min(k, members.size()));
      for (std::size_t i = 0; i < out.size(); ++i) {
        EXPECT_TRUE(is_member(out[i]));
        EXPECT_EQ(dist2<kDim>(pts_[out[i]], q), dist2<kDim>(pts_[sorted[i]], q))
            << "k=" << k << " i=" << i;
        if (i > 0) {
          const double prev = dist2<kDim>(pts_[out[i - 1]], q), cur = dist2<kDim>(pts_[out[i]], q);
          EXPECT_TRUE(prev < cur || (prev == cur && out[i - 1] < out[i]));
        }
      }
    }
  }

  std::vector<Point> pts_;  // grows without reserve(), so the arena reallocates under the index
};

using Implementations =
    ::testing::Types<BruteForceIndex<2>, DynamicIndex<2>, RebuildIndex<2>, RebuildIndex<2, 8, 2>,
                     ForestIndex<2>, ForestIndex<2, 3>,  //
                     BruteForceIndex<5>, DynamicIndex<5>, RebuildIndex<5>, RebuildIndex<5, 8, 2>,
                     ForestIndex<5>, ForestIndex<5, 3>,  //
                     BruteForceIndex<10>, DynamicIndex<10>, RebuildIndex<10>,
                     RebuildIndex<10, 8, 2>, ForestIndex<10>, ForestIndex<10, 3>>;
TYPED_TEST_SUITE(PointIndexTest, Implementations);

// Random points, half of them indexed (as T indexes a subset of T_e), queried
// after every insert early on (every tail/rebuild boundary of small trees) and
// periodically later, with radii from empty to a few dozen neighbours.
TYPED_TEST(PointIndexTest, MatchesBruteForceOnRandomPoints) {
  constexpr std::size_t D = TestFixture::kDim;
  kernels::Rng rng(1000 + D);
  TypeParam index(this->pts_);
  std::vector<std::uint32_t> members;
  for (std::uint32_t step = 0; step < 3000; ++step) {
    typename TypeParam::Point p;
    for (auto& x : p) x = rng.uniform(-1, 1);
    this->pts_.push_back(p);
    if (step % 2 == 0) {
      index.insert(step);
      members.push_back(step);
      ASSERT_EQ(index.size(), members.size());
    }
    if (members.empty() || (step > 300 && step % 97 != 0)) continue;
    for (int qn = 0; qn < (step > 300 ? 8 : 1); ++qn) {
      std::array<double, D> q;
      for (auto& x : q) x = rng.uniform(-1.2, 1.2);
      const double r = rng.uniform(0.0, 0.8) * std::sqrt(static_cast<double>(D));
      this->check_queries(index, members, q.data(), r);
      if (this->HasFailure()) return;  // one failing query is enough output
    }
  }
  EXPECT_EQ(index.ids(), members);
}

// Integer-grid points queried at grid points and midpoints: many exactly equal
// distances, where only the (distance, id) rule fixes the radius order, and
// integer radii, so points exactly on the sphere test that the ball is open.
TYPED_TEST(PointIndexTest, BreaksDistanceTiesById) {
  constexpr std::size_t D = TestFixture::kDim;
  kernels::Rng rng(77 + D);
  TypeParam index(this->pts_);
  std::vector<std::uint32_t> members;
  for (std::uint32_t id = 0; id < 600; ++id) {
    typename TypeParam::Point p;
    for (auto& x : p) x = static_cast<double>(rng.below(4));
    this->pts_.push_back(p);
    index.insert(id);
    members.push_back(id);
    if (id % 37 != 0) continue;
    std::array<double, D> q;
    for (auto& x : q) x = 0.5 * static_cast<double>(rng.below(7));
    this->check_queries(index, members, q.data(), 1.0 + static_cast<double>(rng.below(2)));
    if (this->HasFailure()) return;
  }
}

// Two indices fed the same inserts answer identically (no hidden state).
TYPED_TEST(PointIndexTest, IsDeterministic) {
  constexpr std::size_t D = TestFixture::kDim;
  kernels::Rng rng(5);
  for (int i = 0; i < 1000; ++i) {
    typename TypeParam::Point p;
    for (auto& x : p) x = rng.uniform(0, 1);
    this->pts_.push_back(p);
  }
  TypeParam a(this->pts_), b(this->pts_);
  for (std::uint32_t id = 0; id < 1000; id += 1) a.insert(id), b.insert(id);
  std::vector<std::uint32_t> out_a, out_b;
  for (int qn = 0; qn < 50; ++qn) {
    std::array<double, D> q;
    for (auto& x : q) x = rng.uniform(0, 1);
    EXPECT_EQ(a.nearest(q.data()), b.nearest(q.data()));
    a.knn(q.data(), 9, out_a);
    b.knn(q.data(), 9, out_b);
    EXPECT_EQ(out_a, out_b);
    a.radius(q.data(), 0.3, out_a);
    b.radius(q.data(), 0.3, out_b);
    EXPECT_EQ(out_a, out_b);
  }
}

// The planner keeps a speculative Near query's distances from the caller-owned
// scratch (docs/parallel.md), so the scratch must hold (out[i], the exact squared
// distance) in the order of out, for blocks and tail alike.
TEST(ForestIndexScratch, HoldsEachResultWithItsSquaredDistance) {
  kernels::Rng rng(17);
  std::vector<std::array<double, 2>> pts;
  for (int i = 0; i < 1500; ++i) pts.push_back({rng.uniform(0, 1), rng.uniform(0, 1)});
  ForestIndex<2, 16> index(pts);
  std::vector<std::uint32_t> out;
  std::vector<detail::Match> scratch;
  for (std::uint32_t id = 0; id < pts.size(); ++id) {
    index.insert(id);
    if (id % 97 != 0) continue;
    const std::array<double, 2> q{rng.uniform(0, 1), rng.uniform(0, 1)};
    index.radius(q.data(), 0.2, out, scratch);
    ASSERT_EQ(scratch.size(), out.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      EXPECT_EQ(scratch[i].first, out[i]);
      EXPECT_EQ(scratch[i].second, detail::squared_distance<2>(q.data(), pts[out[i]]));
    }
  }
}

// Deferred builds (a parallel planner's commit hands them to a helper): at
// every stage of a build (offered, being built on another thread while this one
// inserts and queries, built, installed, dropped) every query answers as brute
// force, and the tail is folded in once builds are no longer deferred.
template <int D>
void check_against_brute_force(const ForestIndex<D, 16>& index,
                               const std::vector<std::array<double, D>>& pts,
                               const std::vector<std::uint32_t>& members, kernels::Rng& rng) {
  std::array<double, D> q;
  for (auto& x : q) x = rng.uniform(-1.1, 1.1);
  const double r = rng.uniform(0.05, 0.5);
  std::vector<std::pair<double, std::uint32_t>> all;
  for (const auto m : members) all.emplace_back(detail::squared_distance<D>(q.data(), pts[m]), m);
  std::sort(all.begin(), all.end());
  const std::uint32_t got = index.nearest(q.data());
  // The same point may differ in its last bits between two call sites (FMA
  // contraction), so the nearest distance is compared to a rounding error.
  ASSERT_NEAR(detail::squared_distance<D>(q.data(), pts[got]), all[0].first, 1e-12)
      << got << " vs " << all[0].second;
  std::vector<std::uint32_t> expected, out;
  std::vector<detail::Match> scratch;
  for (const auto& [d2, m] : all)
    if (d2 < r * r) expected.push_back(m);
  index.radius(q.data(), r, out, scratch);
  ASSERT_EQ(out, expected);
  index.knn(q.data(), 9, out);
  ASSERT_EQ(out.size(), std::min<std::size_t>(9, members.size()));
  for (std::size_t i = 0; i < out.size(); ++i) ASSERT_EQ(out[i], all[i].second);
}

template <int D>
void run_deferred_builds(std::uint64_t seed) {
  kernels::Rng rng(seed);
  std::vector<std::array<double, D>> pts;  // no reserve(): it reallocates during builds
  ForestIndex<D, 16> index(pts);
  index.defer_builds(true);
  std::vector<std::uint32_t> members;
  // A plain thread (joined by jthread's assignment and destructor), which
  // ThreadSanitizer sees start and end, unlike Debian's uninstrumented oneTBB.
  std::jthread builder;
  bool building = false;
  int installed = 0, built_elsewhere = 0, dropped = 0, idle_offers = 0;
  const auto add_point = [&](std::uint32_t id) {
    std::array<double, D> p;
    for (auto& x : p) x = rng.uniform(-1, 1);
    pts.push_back(p);
    index.insert(id);
    members.push_back(id);
  };
  for (std::uint32_t id = 0; id < 2500; ++id) {
    add_point(id);
    if (index.build_due()) {
      index.offer_build();
      switch (rng.below(4)) {
        case 0:  // built on another thread while this one inserts and queries
          builder = std::jthread([&index] { index.try_build(); });
          building = true;
          ++built_elsewhere;
          break;
        case 1:  // built here at once
          ASSERT_TRUE(index.try_build());
          break;
        case 2:  // dropped: the ids stay in the tail
          index.defer_builds(false);
          ++dropped;
          index.defer_builds(true);
          break;
        default:  // left unclaimed for a while
          ++idle_offers;
          break;
      }
    }
    if (id % 23 == 0) check_against_brute_force<D>(index, pts, members, rng);
    if (building && id % 40 == 0) {
      builder.join();
      building = false;
    }
    if (!building && index.install_build()) ++installed;
    if (!building && index.build_offered() && index.tail_size() > 100) {
      ASSERT_TRUE(index.try_build());
      ASSERT_TRUE(index.install_build());
      ++installed;
    }
    if (::testing::Test::HasFatalFailure()) return;
  }
  if (builder.joinable()) builder.join();
  index.defer_builds(false);  // installs a built offer
  check_against_brute_force<D>(index, pts, members, rng);
  // Sync merges again: one insert folds the long tail in.
  for (std::uint32_t id = 2500; id < 2600; ++id) add_point(id);
  EXPECT_LT(index.tail_size(), 16u);
  for (int k = 0; k < 20; ++k) check_against_brute_force<D>(index, pts, members, rng);
  EXPECT_EQ(index.ids(), members);
  // Every stage was reached.
  EXPECT_GT(installed, 10);
  EXPECT_GT(built_elsewhere, 3);
  EXPECT_GT(dropped, 3);
  EXPECT_GT(idle_offers, 3);
}

TEST(ForestIndexDeferred, AnswersAsBruteForceAtEveryStageOfABuild2D) { run_deferred_builds<2>(41); }
TEST(ForestIndexDeferred, AnswersAsBruteForceAtEveryStageOfABuild5D) { run_deferred_builds<5>(43); }

// Near results are sorted by insertion up to kInsertionSortMax points, by ranks
// up to kRankSortMax (falling back to insertion when two distances tie) and by
// buckets beyond: the same order every way, ties (equal distances) broken by id.
TEST(EmitSorted, EveryPathGivesTheCanonicalOrder) {
  kernels::Rng rng(29);
  for (int trial = 0; trial < 1200; ++trial) {
    const auto n = static_cast<std::size_t>(trial % 4 == 3 ? 250 + (trial * 7) % 1200
                                                           : trial % (detail::kRankSortMax + 8));
    std::vector<detail::Match> m;
    for (std::size_t i = 0; i < n; ++i) {
      const double d2 =
          trial % 3 == 0 ? std::floor(rng.uniform(0, 4)) : rng.uniform(0, 1e3);  // ties / none
      m.emplace_back(static_cast<std::size_t>(rng.uniform(0, 4e9)), d2);
    }
    if (trial % 50 == 7 && n > 0) m[n / 2].second = -0.0;  // equal to +0.0: a tie
    if (trial % 3 == 1 && n > 1) m[n - 1].second = m[trial % (n - 1)].second;  // one tied pair
    if (trial % 3 == 2 && n > 1 && trial % 7 == 0) {  // +0 and -0: a tie by value, not by bits
      m[0].second = 0.0;
      m[n - 1].second = -0.0;
    }
    if (trial % 11 == 5 && n > 2) m[1].second = std::numeric_limits<double>::infinity();
    std::vector<detail::Match> expected = m;
    std::sort(expected.begin(), expected.end(), [](const detail::Match& a, const detail::Match& b) {
      return a.second < b.second || (a.second == b.second && a.first < b.first);
    });
    std::vector<std::uint32_t> out;
    detail::emit_sorted(m, out);
    ASSERT_EQ(m, expected) << "trial " << trial << " n " << n;
    ASSERT_EQ(out.size(), n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(out[i], expected[i].first);
  }
}

}  // namespace
}  // namespace carrt::spatial
