// Every batched kernel against its scalar reference, with fixed seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "carrt/kernels/polyline_batch.hpp"
#include "carrt/kernels/rng.hpp"
#include "carrt/kernels/rollout_batch.hpp"
#include "carrt/kernels/segment_cost.hpp"
#include "test_support.hpp"

namespace carrt::kernels {
namespace {

Grid2 smooth_map(double scale) {
  return test::grid_from(61, 61, -15, 15, [scale](double x, double y) {
    return scale * (0.55 + 0.5 * std::sin(0.4 * x + 0.3) * std::cos(0.3 * y - 0.2));
  });
}

PlanarFeasibility scene() {
  PlanarFeasibility f;
  f.lo[0] = f.lo[1] = -15;
  f.hi[0] = f.hi[1] = 15;
  f.box_x0 = {-4};
  f.box_x1 = {1};
  f.box_y0 = {-3};
  f.box_y1 = {4};
  f.disc_x = {5};
  f.disc_y = {-4};
  f.disc_r2 = {4};
  return f;
}

bool rel_near(double a, double b, double rel) {
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::abs(a - b) <= rel * std::max(1.0, std::abs(b));
}

// One batch of rollout samples: per lane a start heading and m (u, t) primitives
// drawn in that order from `rng`, u from [u_lo, u_hi], t from [t_lo, t_hi].
template <std::size_t m>
struct RandomLanes {
  static constexpr std::size_t W = simd::kLanes;
  std::vector<double> prim = std::vector<double>(W * 2 * m);
  std::array<double, W> theta{};
  std::array<const double*, W> ptr{};
  RandomLanes(Rng& rng, double u_lo, double u_hi, double t_lo, double t_hi) {
    for (std::size_t l = 0; l < W; ++l) {
      theta[l] = rng.uniform(-3.1, 3.1);
      for (std::size_t j = 0; j < m; ++j) {
        prim[l * 2 * m + 2 * j] = rng.uniform(u_lo, u_hi);
        prim[l * 2 * m + 2 * j + 1] = rng.uniform(t_lo, t_hi);
      }
      ptr[l] = &prim[l * 2 * m];
    }
  }
};

template <class Model>
void check_rollouts(const Model& model,
                    double (*step_ref)(const Model&, double, double, double, double),
                    const PlanarFeasibility& feas = scene()) {
  UnicycleParams up;
  up.t_max = 4.0;
  Rng rng(3);
  constexpr std::size_t m = 6, W = simd::kLanes;
  int infeasible = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // u beyond u_max and t beyond [0, t_max]: both clamped.
    const RandomLanes<m> lanes(rng, -2.5, 2.5, -0.5, 5.0);
    const auto& theta = lanes.theta;
    const auto& ptr = lanes.ptr;
    std::array<double, W> cost{}, ex{}, ey{};
    const std::size_t count = 1 + static_cast<std::size_t>(trial) % W;
    const double x0 = -10, y0 = 2;
    rollout_unicycle_batch(up, x0, y0, theta.data(), ptr.data(), count, m, feas, model, cost.data(),
                           ex.data(), ey.data());
    for (std::size_t l = 0; l < count; ++l) {
      std::vector<double> pts;
      const double ref = rollout_unicycle(
          up, x0, y0, theta[l], ptr[l], m,
          [&](double a, double b, double c, double d) { return step_ref(model, a, b, c, d); },
          [&](double x, double y) { return feas.free(x, y); }, &pts);
      EXPECT_TRUE(rel_near(cost[l], ref, 1e-9))
          << trial << "/" << l << ": " << cost[l] << " vs " << ref;
      if (std::isinf(ref)) {
        ++infeasible;
        continue;
      }
      EXPECT_NEAR(ex[l], pts[pts.size() - 2], 1e-9);
      EXPECT_NEAR(ey[l], pts.back(), 1e-9);
    }
  }
  EXPECT_GT(infeasible, 5);  // the scene does cut some rollouts short
}

double integral_step_ref(const IntegralStepCost& m, double x0, double y0, double x1, double y1) {
  return (0.5 * (m.map->sample(x0, y0) + m.map->sample(x1, y1)) + m.epsilon) *
         std::hypot(x1 - x0, y1 - y0);
}
double work_step_ref(const WorkStepCost& m, double x0, double y0, double x1, double y1) {
  return mechanical_work_step(m.params, std::hypot(x1 - x0, y1 - y0),
                              m.height->sample(x1, y1) - m.height->sample(x0, y0));
}

// simd::gather uses the hardware gather on AVX2 / AVX-512 (intrinsics, not
// xsimd's generic path): every lane must load exactly its own element.
TEST(SimdGather, LoadsEachLanesElement) {
  std::vector<double> v(4096);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.25 * static_cast<double>(i) - 7.0;
  Rng rng(17, 0);
  for (int trial = 0; trial < 200; ++trial) {
    std::array<std::int64_t, simd::kLanes> idx{};
    for (auto& i : idx)
      i = static_cast<std::int64_t>(rng.uniform() * static_cast<double>(v.size() - 1));
    const simd::Batch b = simd::gather(v.data(), simd::Index::load_unaligned(idx.data()));
    std::array<double, simd::kLanes> out{};
    simd::store(b, out.data());
    for (std::size_t l = 0; l < simd::kLanes; ++l)
      ASSERT_EQ(out[l], v[static_cast<std::size_t>(idx[l])]) << "lane " << l;
  }
}

// simd::gather_pair (one 64-bit gather, then both halves widened): every lane
// gets exactly its own word's two floats, scalar and batch alike.
TEST(SimdGather, PairLoadsEachLanesWord) {
  std::vector<std::uint64_t> w(4096);
  std::vector<float> lo(w.size()), hi(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    lo[i] = 0.5f * static_cast<float>(i) - 3.0f;
    hi[i] = -1.25f * static_cast<float>(i) + 0.125f;
    std::uint32_t a, b;
    std::memcpy(&a, &lo[i], 4);
    std::memcpy(&b, &hi[i], 4);
    w[i] = a | (static_cast<std::uint64_t>(b) << 32);
  }
  Rng rng(19, 0);
  for (int trial = 0; trial < 200; ++trial) {
    std::array<std::int64_t, simd::kLanes> idx{};
    for (auto& i : idx)
      i = static_cast<std::int64_t>(rng.uniform() * static_cast<double>(w.size() - 1));
    simd::Batch l, h;
    simd::gather_pair(w.data(), simd::Index::load_unaligned(idx.data()), l, h);
    std::array<double, simd::kLanes> ol{}, oh{};
    simd::store(l, ol.data());
    simd::store(h, oh.data());
    for (std::size_t k = 0; k < simd::kLanes; ++k) {
      const auto i = static_cast<std::size_t>(idx[k]);
      ASSERT_EQ(ol[k], static_cast<double>(lo[i])) << "lane " << k;
      ASSERT_EQ(oh[k], static_cast<double>(hi[i])) << "lane " << k;
      double sl, sh;
      simd::gather_pair(w.data(), idx[k], sl, sh);
      ASSERT_EQ(sl, ol[k]);
      ASSERT_EQ(sh, oh[k]);
    }
  }
}

// The ranking copy's lookups against Grid2's, inside and outside the map, on a
// non-square grid, for maps of ordinary, negative and huge values (the scaling
// keeps 1e300 from overflowing single precision).
TEST(PairGrid, LookupsMatchGridWithinSinglePrecision) {
  for (const double magnitude : {1.0, 1e-3, 1e300}) {
    Grid2 g;
    g.rows = 19;
    g.cols = 33;
    g.xmin = -4;
    g.xmax = 5;
    g.ymin = -2;
    g.ymax = 3;
    Rng rng(23, 0);
    for (std::size_t i = 0; i < g.rows * g.cols; ++i)
      g.values.push_back(magnitude * rng.uniform(-1, 1));
    const PairGrid2 pg(g);
    const double largest = magnitude;
    for (int trial = 0; trial < 100; ++trial) {
      std::array<double, simd::kLanes> x{}, y{};
      for (std::size_t l = 0; l < simd::kLanes; ++l) {
        x[l] = rng.uniform(-6, 7);
        y[l] = rng.uniform(-3, 4);
      }
      std::array<double, simd::kLanes> batch{};
      simd::store(bilinear(pg, simd::load(x.data()), simd::load(y.data())), batch.data());
      for (std::size_t l = 0; l < simd::kLanes; ++l) {
        const double exact = g.sample(x[l], y[l]);
        const double ranked = bilinear(pg, x[l], y[l]);
        ASSERT_TRUE(std::isfinite(ranked));
        EXPECT_NEAR(ranked, exact, 2e-7 * largest) << x[l] << ", " << y[l];
        EXPECT_NEAR(batch[l], ranked, 1e-12 * largest) << "lane " << l;
      }
    }
  }
}

TEST(RolloutBatch, IntegralMatchesScalarReference) {
  const Grid2 g = smooth_map(1.0);
  check_rollouts(IntegralStepCost{&g, 0.01}, integral_step_ref);
}

TEST(RolloutBatch, WorkMatchesScalarReference) {
  const Grid2 g = smooth_map(2.0);
  check_rollouts(WorkStepCost{&g, MechanicalWorkParams{}}, work_step_ref);
}

// Many small obstacles over the rollout scene's square, boxes and discs alternating.
PlanarFeasibility dense_scene(std::uint64_t seed, std::size_t n, double extent, double size) {
  PlanarFeasibility f;
  f.lo[0] = f.lo[1] = -extent;
  f.hi[0] = f.hi[1] = extent;
  Rng rng(seed);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = rng.uniform(-extent, extent), y = rng.uniform(-extent, extent);
    const double r = rng.uniform(0.1, 1.0) * size;
    if (k % 2 == 0) {
      f.box_x0.push_back(x - r);
      f.box_x1.push_back(x + r);
      f.box_y0.push_back(y - 0.5 * r);
      f.box_y1.push_back(y + 0.5 * r);
    } else {
      f.disc_x.push_back(x);
      f.disc_y.push_back(y);
      f.disc_r2.push_back(r * r);
    }
  }
  return f;
}

// The cell index changes which obstacles free() tests, never its answer: scalar
// and batch, indexed and scanned, on random points, box edges and corners and
// disc rims, at several scales (fixed seeds). Exactly on a rim the scan's SIMD
// disc test may round differently from its scalar form (the compiler may fuse
// dx*dx + dy*dy into an FMA in one and not the other), so there a lane is held
// to the indexed scalar answer, which is what it computes.
void expect_index_keeps_answers(const PlanarFeasibility& scan, std::uint64_t seed,
                                bool overlapping = false) {
  const std::size_t n = scan.box_x0.size() + scan.disc_x.size();
  PlanarFeasibility indexed = scan;
  indexed.build_index();
  EXPECT_EQ(indexed.index.active(), n >= PlanarFeasibility::kIndexFrom && !overlapping) << n;
  indexed.build_index(1);  // the index also for the few obstacles the default scans
  EXPECT_EQ(indexed.index.active(), !overlapping) << n;
  std::vector<double> xs, ys;
  Rng rng(seed);
  const double w = scan.hi[0] - scan.lo[0];
  for (int t = 0; t < 4000; ++t) {  // also a little outside the bounds
    xs.push_back(scan.lo[0] + rng.uniform(-0.05, 1.05) * w);
    ys.push_back(scan.lo[1] + rng.uniform(-0.05, 1.05) * w);
  }
  for (std::size_t i = 0; i < scan.box_x0.size(); ++i) {
    xs.insert(xs.end(), {scan.box_x0[i], scan.box_x1[i], scan.box_x1[i]});
    ys.insert(ys.end(), {scan.box_y0[i], 0.5 * (scan.box_y0[i] + scan.box_y1[i]), scan.box_y1[i]});
  }
  const std::size_t rims_from = xs.size();
  for (std::size_t i = 0; i < scan.disc_x.size(); ++i)
    for (int k = 0; k < 8; ++k) {
      const double r = std::sqrt(scan.disc_r2[i]), a = 0.7853981633974483 * k;
      xs.push_back(scan.disc_x[i] + r * std::cos(a));
      ys.push_back(scan.disc_y[i] + r * std::sin(a));
    }
  while (xs.size() % simd::kLanes != 0) {
    xs.push_back(0.0);
    ys.push_back(0.0);
  }
  const auto lanes_of = [](const auto& mask) {
    alignas(64) std::array<double, simd::kLanes> v{};
    simd::store(simd::select(mask, simd::Batch(1.0), simd::Batch(0.0)), v.data());
    return v;
  };
  int blocked = 0;
  for (std::size_t b = 0; b < xs.size(); b += simd::kLanes) {
    const simd::Batch bx = simd::load(&xs[b]), by = simd::load(&ys[b]);
    const auto got = lanes_of(indexed.free(bx, by)), got_scan = lanes_of(scan.free(bx, by));
    for (std::size_t l = 0; l < simd::kLanes; ++l) {
      const std::size_t k = b + l;
      const bool want = static_cast<bool>(scan.free(xs[k], ys[k]));
      const bool indexed_scalar = static_cast<bool>(indexed.free(xs[k], ys[k]));
      ASSERT_EQ(indexed_scalar, want) << xs[k] << "," << ys[k];
      if (k < rims_from) {
        ASSERT_EQ(got[l] != 0.0, want) << "lane " << l << ": " << xs[k] << "," << ys[k];
        ASSERT_EQ(got_scan[l] != 0.0, want) << "lane " << l << ": " << xs[k] << "," << ys[k];
      } else if (indexed.index.active()) {
        ASSERT_EQ(got[l] != 0.0, indexed_scalar) << "lane " << l << ": " << xs[k] << "," << ys[k];
      }
      blocked += want ? 0 : 1;
    }
  }
  EXPECT_GT(blocked, 100);
}

TEST(PlanarFeasibility, CellIndexKeepsEveryAnswer) {
  for (const std::size_t n : {1u, 5u, 31u, 32u, 80u, 400u, 3000u})
    expect_index_keeps_answers(dense_scene(n, n, 15.0, n > 100 ? 0.4 : 3.0), 100 + n);
  expect_index_keeps_answers(dense_scene(3, 600, 1e-6, 5e-8), 4);      // a micrometre scene
  expect_index_keeps_answers(dense_scene(5, 600, 1e9, 4e7), 6);        // a huge one
  expect_index_keeps_answers(dense_scene(7, 300, 1.0, 4.0), 8, true);  // big overlapping: scan
}

// Rollouts through 2 000 obstacles, indexed: the scalar reference agrees, and
// each lane's cost and end point are bit for bit those of the scanning kernel.
TEST(RolloutBatch, ManyObstaclesIndexedMatchesScan) {
  const Grid2 g = smooth_map(1.0);
  const IntegralStepCost model{&g, 0.01};
  const PlanarFeasibility scan = dense_scene(21, 2000, 15.0, 0.12);
  PlanarFeasibility indexed = scan;
  indexed.build_index();
  ASSERT_TRUE(indexed.index.active());
  check_rollouts(model, integral_step_ref, indexed);
  UnicycleParams up;
  up.t_max = 4.0;
  Rng rng(23);
  constexpr std::size_t m = 6, W = simd::kLanes;
  int cut = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const RandomLanes<m> lanes(rng, -1.5, 1.5, 0.0, 1.0);
    std::array<double, W> c0{}, x0{}, y0{}, c1{}, x1{}, y1{};
    rollout_unicycle_batch(up, 1.0, -2.0, lanes.theta.data(), lanes.ptr.data(), W, m, scan, model,
                           c0.data(), x0.data(), y0.data());
    rollout_unicycle_batch(up, 1.0, -2.0, lanes.theta.data(), lanes.ptr.data(), W, m, indexed,
                           model, c1.data(), x1.data(), y1.data());
    for (std::size_t l = 0; l < W; ++l) {
      ASSERT_EQ(std::memcmp(&c0[l], &c1[l], sizeof(double)), 0) << c0[l] << " vs " << c1[l];
      ASSERT_EQ(x0[l], x1[l]);
      ASSERT_EQ(y0[l], y1[l]);
      cut += std::isinf(c0[l]) ? 1 : 0;
    }
  }
  EXPECT_GT(cut, 20);  // the obstacles do stop rollouts
}

template <class Model>
void check_polylines(const Model& model) {
  Rng rng(5);
  constexpr std::size_t n = 8, W = simd::kLanes;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<double> pts(W * 2 * n);
    for (auto& v : pts) v = rng.uniform(-14, 14);
    pts[2] = pts[0];  // a zero-length segment in lane 0
    pts[3] = pts[1];
    std::array<const double*, W> ptr{};
    for (std::size_t l = 0; l < W; ++l) ptr[l] = &pts[l * 2 * n];
    std::array<double, W> out{};
    const std::size_t count = 1 + static_cast<std::size_t>(trial) % W;
    polyline_costs_batch(model, ptr.data(), count, n, out.data());
    for (std::size_t l = 0; l < count; ++l) {
      const double ref = polyline_cost(model, ptr[l], n);
      EXPECT_TRUE(rel_near(out[l], ref, 1e-12)) << out[l] << " vs " << ref;
    }
  }
}

TEST(PolylineBatch, IntegralMatchesScalarAndApproximatesExactCost) {
  const Grid2 g = smooth_map(1.0);
  const auto rank = make_rank_grid(std::make_shared<const Grid2>(g));
  const IntegralPolylineCost model{rank.get(), 0.01, std::min(g.hx(), g.hy())};
  check_polylines(model);
  // The ranking cost is close to the exact per-cell cost on a smooth map.
  const double pts[] = {-12, -3, -2, 9, 7, 1, 13, 12};
  double exact = 0;
  for (int i = 1; i < 4; ++i)
    exact += line_integral_exact(g, &pts[2 * i - 2], &pts[2 * i]) +
             0.01 * std::hypot(pts[2 * i] - pts[2 * i - 2], pts[2 * i + 1] - pts[2 * i - 1]);
  EXPECT_NEAR(polyline_cost(model, pts, 4), exact, 1e-3 * exact);
}

// The certified edge bound: below the exact integral on every segment, on smooth
// maps (GP-like sines of three wavelengths), on cell-scale noise and on a cliff (a
// step of 10 between two columns), scalar and batch (on the ranking copy); tight
// where the map is smooth (within its error rate, which the tolerance sets), and
// min_value * length where it cannot be applied (outside the grid, a NaN map).
TEST(EdgeBound, StaysBelowTheExactIntegralWithinItsErrorRate) {
  const auto sines = [](double wavelength) {
    return test::grid_from(301, 301, -15, 15, [wavelength](double x, double y) {
      return 0.55 + 0.5 * std::sin(6.28 * x / wavelength + 0.3) * std::cos(6.28 * y / wavelength);
    });
  };
  Rng noise_rng(5);
  std::vector<Grid2> maps = {
      sines(3.0), sines(10.0), sines(30.0),
      test::grid_from(61, 41, -15, 15, [&](double, double) { return noise_rng.uniform(0.0, 2.0); }),
      test::grid_from(121, 121, -15, 15, [](double x, double) { return x < 0.1 ? 0.5 : 10.5; })};
  Rng rng(33);
  for (std::size_t m = 0; m < maps.size(); ++m) {
    SCOPED_TRACE(m);
    const Grid2& g = maps[m];
    const IntegralEdgeBound eb = make_integral_edge_bound(g, kEdgeBoundTolerance);
    ASSERT_GT(eb.step, 0.0);
    EXPECT_GE(eb.step, std::min(g.hx(), g.hy()));
    double mean = 0;
    for (const double v : g.values) mean += std::abs(v);
    mean /= static_cast<double>(g.values.size());
    const auto rank = make_rank_grid(std::make_shared<const Grid2>(g));
    constexpr int kSegments = 64;
    std::vector<double> ax(kSegments), ay(kSegments), batch(kSegments);
    double worst_gap = 0;
    for (int trial = 0; trial < 20; ++trial) {
      // Short and long segments to one end, as Choose_Parent asks for them.
      const double b[] = {rng.uniform(-15, 15), rng.uniform(-15, 15)};
      for (int k = 0; k < kSegments; ++k) {
        const double r = k % 2 ? rng.uniform(0.0, 3.0) : rng.uniform(0.0, 30.0);
        const double phi = rng.uniform(0.0, 6.283185307179586);
        ax[k] = std::clamp(b[0] + r * std::cos(phi), -15.0, 15.0);
        ay[k] = std::clamp(b[1] + r * std::sin(phi), -15.0, 15.0);
      }
      integral_edge_bounds(eb, *rank, ax.data(), ay.data(), b[0], b[1], kSegments, batch.data());
      for (int k = 0; k < kSegments; ++k) {
        const double a[] = {ax[k], ay[k]};
        const double exact = line_integral_exact(g, a, b);
        const double scalar = eb.lower(g, a, b);
        const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
        ASSERT_LE(scalar, exact) << a[0] << " " << a[1] << " -> " << b[0] << " " << b[1];
        ASSERT_LE(batch[k], exact) << a[0] << " " << a[1] << " -> " << b[0] << " " << b[1];
        EXPECT_GE(scalar, eb.floor_rate() * len * (1 - 1e-12));
        if (len > 0.5) worst_gap = std::max(worst_gap, (exact - scalar) / (len * mean));
      }
    }
    // On smooth maps the bound is within twice its error rate (the tolerance)
    // of the exact cost: it rules out most candidate edges.
    if (m < 3) {
      EXPECT_LE(worst_gap, 2 * kEdgeBoundTolerance + 1e-6);
    }
  }
  // Outside the grid (its clamped edge has kinks the bound does not cover) and on
  // a map no loader accepts, only min_value * length is claimed.
  const Grid2 g = sines(10.0);
  const IntegralEdgeBound eb = make_integral_edge_bound(g, kEdgeBoundTolerance);
  const double out[] = {-16, 0}, in[] = {3, 2};
  EXPECT_DOUBLE_EQ(eb.lower(g, out, in), eb.floor_rate() * std::hypot(19.0, 2.0));
  Grid2 bad = g;
  bad.values[7] = std::numeric_limits<double>::quiet_NaN();
  const IntegralEdgeBound nan_bound = make_integral_edge_bound(bad, kEdgeBoundTolerance);
  EXPECT_EQ(nan_bound.step, 0.0);
  const double p[] = {0, 0}, q[] = {3, 4};
  EXPECT_DOUBLE_EQ(nan_bound.lower(bad, p, q), nan_bound.floor_rate() * 5.0);
}

// ranking_step's promise: on any line the midpoint rule at that step is within
// kRankingTolerance of the map's mean |value| per metre of the exact integral
// (plus the ranking copy's single-precision rounding), never coarser than the
// map's curvature allows, never finer than a cell. Planes rank in one step per
// segment, exactly; cell-scale noise ranks at one cell.
TEST(RankingStep, KeepsTheMidpointErrorWithinItsShareOfTheMeanCost) {
  const auto fine = [](double wavelength) {
    return test::grid_from(301, 301, -15, 15, [wavelength](double x, double y) {
      return 0.55 + 0.5 * std::sin(6.28 * x / wavelength + 0.3) * std::cos(6.28 * y / wavelength);
    });
  };
  Rng rng(21);
  for (const double wavelength : {3.0, 10.0, 30.0}) {
    SCOPED_TRACE(wavelength);
    const Grid2 g = fine(wavelength);
    const double h = ranking_step(g), cell = g.hx();
    EXPECT_GT(h, cell);
    double mean = 0;
    for (const double v : g.values) mean += std::abs(v);
    mean /= static_cast<double>(g.values.size());
    const auto rank = make_rank_grid(std::make_shared<const Grid2>(g));
    const IntegralPolylineCost model{rank.get(), 0.0, h};
    double worst = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const double pts[] = {rng.uniform(-15, 15), rng.uniform(-15, 15), rng.uniform(-15, 15),
                            rng.uniform(-15, 15)};
      const double len = std::hypot(pts[2] - pts[0], pts[3] - pts[1]);
      const double err =
          std::abs(polyline_cost(model, pts, 2) - line_integral_exact(g, pts, pts + 2));
      worst = std::max(worst, err / (len * mean));
    }
    EXPECT_LE(worst, kRankingTolerance + 1e-6);
    // Four times the step breaks the tolerance on some line: the bound (a worst
    // case, about 7x the worst error seen here) does not make the step needlessly fine.
    if (wavelength == 3.0) {
      const IntegralPolylineCost coarse{rank.get(), 0.0, 4 * h};
      double worst_coarse = 0;
      for (int trial = 0; trial < 400; ++trial) {
        const double pts[] = {rng.uniform(-15, 15), rng.uniform(-15, 15), rng.uniform(-15, 15),
                              rng.uniform(-15, 15)};
        const double len = std::hypot(pts[2] - pts[0], pts[3] - pts[1]);
        worst_coarse = std::max(worst_coarse, std::abs(polyline_cost(coarse, pts, 2) -
                                                       line_integral_exact(g, pts, pts + 2)) /
                                                  (len * mean));
      }
      EXPECT_GT(worst_coarse, kRankingTolerance);  // 0.024 against 0.0015 at the step
    }
  }
  // Longer waves rank in longer steps.
  EXPECT_LT(ranking_step(fine(3.0)), ranking_step(fine(10.0)));
  // A plane: no curvature, one step per segment, and the midpoint rule is exact.
  const Grid2 plane =
      test::grid_from(31, 31, -15, 15, [](double x, double y) { return 2.0 + 0.1 * x - 0.05 * y; });
  EXPECT_EQ(ranking_step(plane), std::hypot(30.0, 30.0));
  const auto plane_rank = make_rank_grid(std::make_shared<const Grid2>(plane));
  const IntegralPolylineCost flat{plane_rank.get(), 0.0, ranking_step(plane)};
  const double seg[] = {-12, -3, 9, 11};
  EXPECT_NEAR(polyline_cost(flat, seg, 2), line_integral_exact(plane, seg, seg + 2), 1e-5);
  // Noise at the scale of a cell: one cell, the step the ranking always had.
  Rng noise(3);
  const Grid2 rough =
      test::grid_from(61, 61, -15, 15, [&](double, double) { return noise.uniform(0.5, 1.5); });
  EXPECT_EQ(ranking_step(rough), rough.hx());
  // A map that skipped validation (a NaN value) ranks at one cell, not at NaN.
  Grid2 broken = plane;
  broken.values[40] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ranking_step(broken), broken.hx());
}

TEST(PolylineBatch, WorkMatchesScalarAndApproximatesExactCost) {
  const Grid2 g = smooth_map(2.0);
  const auto rank = make_rank_grid(std::make_shared<const Grid2>(g));
  const WorkPolylineCost model{rank.get(), MechanicalWorkParams{}, 0.01};
  check_polylines(model);
  const double pts[] = {-12, -3, -2, 9, 7, 1, 13, 12};
  double exact = 0;
  for (int i = 1; i < 4; ++i)
    exact += mechanical_work_segment(g, MechanicalWorkParams{}, &pts[2 * i - 2], &pts[2 * i]);
  EXPECT_NEAR(polyline_cost(model, pts, 4), exact, 1e-3 * exact);
}

TEST(EdgeBatch, ExactIntegralMatchesScalarKernel) {
  const Grid2 g = smooth_map(1.0);
  Rng rng(9);
  for (std::size_t n : {1u, 3u, 17u, 64u}) {
    std::vector<double> ax(n), ay(n), bx(n), by(n), out(n);
    for (std::size_t i = 0; i < n; ++i) {
      ax[i] = rng.uniform(-16, 16);  // some beyond the map: clamped values
      ay[i] = rng.uniform(-16, 16);
      const double len = i % 5 == 0 ? 0.0 : rng.uniform(0.01, 6.0), dir = rng.uniform(0, 6.3);
      bx[i] = ax[i] + len * std::cos(dir);
      by[i] = ay[i] + len * std::sin(dir);
    }
    line_integral_exact_batch(g, ax.data(), ay.data(), bx.data(), by.data(), n, out.data());
    for (std::size_t i = 0; i < n; ++i) {
      const double a[2] = {ax[i], ay[i]}, b[2] = {bx[i], by[i]};
      EXPECT_TRUE(rel_near(out[i], line_integral_exact(g, a, b), 1e-12)) << i;
    }
  }
}

}  // namespace
}  // namespace carrt::kernels
