#pragma once
// Cross-entropy adaptive sampling for the SCERRT* and TCERRT* baselines
// (Kobilarov, "Cross-entropy motion planning", IJRR 2012, as the CARRT* paper
// describes them): RRT* whose x_rand is drawn, once solutions exist, from a
// density fitted to the cheapest goal paths found so far, mixed with the
// ordinary uniform sampling. docs/planners.md ("SCERRT* and TCERRT*") states
// every choice made where the paper is silent.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include "carrt/engine/settings.hpp"
#include "carrt/kernels/cross_entropy.hpp"
#include "carrt/kernels/rng.hpp"

namespace carrt {

/// Points of `path` at the arc-length fractions `fractions` (each in [0, 1],
/// increasing) of its length. A path of zero length (or one point) gives its
/// first point for every fraction. O(path.size() + fractions.size()).
template <int D>
std::vector<std::array<double, D>> resample_polyline(const std::vector<std::array<double, D>>& path,
                                                     const std::vector<double>& fractions) {
  std::vector<std::array<double, D>> out;
  out.reserve(fractions.size());
  if (path.empty()) return out;
  std::vector<double> cum(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    double s = 0;
    for (int k = 0; k < D; ++k) s += (path[i][k] - path[i - 1][k]) * (path[i][k] - path[i - 1][k]);
    cum[i] = cum[i - 1] + std::sqrt(s);
  }
  const double total = cum.back();
  std::size_t seg = 1;
  for (const double f : fractions) {
    if (!(total > 0)) {
      out.push_back(path.front());
      continue;
    }
    const double at = std::clamp(f, 0.0, 1.0) * total;
    while (seg + 1 < path.size() && cum[seg] < at) ++seg;
    const double len = cum[seg] - cum[seg - 1];
    const double t = len > 0 ? std::clamp((at - cum[seg - 1]) / len, 0.0, 1.0) : 0.0;
    std::array<double, D> p;
    for (int k = 0; k < D; ++k) p[k] = path[seg - 1][k] + t * (path[seg][k] - path[seg - 1][k]);
    out.push_back(p);
  }
  return out;
}

/// A bounded archive of distinct goal paths, cheapest first. Two paths are the
/// same route when their points at 16 equal arc-length fractions are on average
/// closer than `same_route_distance`; a cheaper copy of an archived route
/// replaces it, a dearer one is ignored. When full, the dearest route leaves.
/// Threading: single writer. Complexity of add: O(capacity * 16 + path length).
template <int D>
class EliteArchive {
 public:
  using State = std::array<double, D>;
  struct Entry {
    std::vector<State> path;
    double cost;
    std::vector<State> signature;  // the 16 points used for the same-route test
  };

  EliteArchive(std::size_t capacity, double same_route_distance)
      : capacity_(std::max<std::size_t>(1, capacity)), same_route_distance_(same_route_distance) {}

  /// Offers a path of exact cost `cost`; true when the archive changed.
  bool add(const std::vector<State>& path, double cost) {
    if (path.empty() || !std::isfinite(cost)) return false;
    static const std::vector<double> kFractions = [] {
      std::vector<double> f;
      for (int i = 0; i < 16; ++i) f.push_back((i + 0.5) / 16.0);
      return f;
    }();
    Entry e{path, cost, resample_polyline<D>(path, kFractions)};
    std::size_t same = entries_.size();
    double closest = same_route_distance_;
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const double d = mean_distance(entries_[i].signature, e.signature);
      if (d < closest) {
        closest = d;
        same = i;
      }
    }
    if (same < entries_.size()) {
      if (!(cost < entries_[same].cost)) return false;
      entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(same));
    }
    // Stable: among equal costs the older entry stays first.
    auto at = std::upper_bound(entries_.begin(), entries_.end(), cost,
                               [](double c, const Entry& x) { return c < x.cost; });
    entries_.insert(at, std::move(e));
    if (entries_.size() > capacity_) entries_.pop_back();
    return true;
  }

  /// The cheapest ceil(fraction * size()) entries (at least one if any exist).
  std::vector<const Entry*> elite(double fraction) const {
    std::vector<const Entry*> out;
    if (entries_.empty()) return out;
    const auto n = std::clamp<std::size_t>(
        static_cast<std::size_t>(
            std::ceil(fraction * static_cast<double>(entries_.size()) - 1e-12)),
        1, entries_.size());
    for (std::size_t i = 0; i < n; ++i) out.push_back(&entries_[i]);
    return out;
  }

  std::size_t size() const { return entries_.size(); }
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  static double mean_distance(const std::vector<State>& a, const std::vector<State>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      double d2 = 0;
      for (int k = 0; k < D; ++k) d2 += (a[i][k] - b[i][k]) * (a[i][k] - b[i][k]);
      s += std::sqrt(d2);
    }
    return s / static_cast<double>(a.size());
  }

  std::size_t capacity_;
  double same_route_distance_;
  std::vector<Entry> entries_;
};

/// CE smoothing of a refitted distribution: mean and covariance of every
/// primitive become alpha * fresh + (1 - alpha) * current. Both inputs carry
/// the variance floor, so the result does too. Shapes must agree.
inline void smooth_gaussians(const kernels::GaussianPrimitives& fresh, double alpha,
                             kernels::GaussianPrimitives& current) {
  for (std::size_t j = 0; j < current.mean.size(); ++j) {
    current.mean[j] = alpha * fresh.mean[j] + (1 - alpha) * current.mean[j];
    current.cov[j] = alpha * fresh.cov[j] + (1 - alpha) * current.cov[j];
  }
}

/// Common part of the two samplers: the elite archive and when to refit.
/// `observe` is called with each new best goal path; `draw` decides, from the
/// caller's random stream only, whether this RRT* sample comes from the fitted
/// density (true, x written) or from the planner's own sampling (false). Before
/// the first solution draw() returns false without touching the stream, so
/// the planner behaves exactly as RRT*. Threading: one planner, single thread.
template <int D>
class CeSampler {
 public:
  using State = std::array<double, D>;
  virtual ~CeSampler() = default;

  /// Offers a goal path (start first) of exact cost `cost` and refits the
  /// density when the archive changed. O(archive + elite path lengths).
  void observe(const std::vector<State>& path, double cost) {
    if (!archive_.add(path, cost)) return;
    fit(archive_.elite(s_.ce_sampling_elite));
    ++fits_;
  }
  /// True (and x set) when this sample is drawn from the CE density.
  virtual bool draw(kernels::Rng& rng, State& x) = 0;

  bool ready() const { return fits_ > 0; }
  std::size_t fits() const { return fits_; }
  const EliteArchive<D>& archive() const { return archive_; }

 protected:
  CeSampler(const PlannerSettings& s, const double* lo, const double* hi)
      : s_(s), archive_(s.ce_sampling_archive, s.ce_sampling_min_sigma) {
    for (int k = 0; k < D; ++k) {
      lo_[k] = lo[k];
      hi_[k] = hi[k];
    }
  }
  virtual void fit(const std::vector<const typename EliteArchive<D>::Entry*>& elite) = 0;
  void clamp(double* x) const {
    for (int k = 0; k < D; ++k) x[k] = std::clamp(x[k], lo_[k], hi_[k]);
  }
  double min_var() const { return s_.ce_sampling_min_sigma * s_.ce_sampling_min_sigma; }
  /// The first fit is taken as is; later ones are smoothed into the current one.
  void adopt(const kernels::GaussianPrimitives& fresh, kernels::GaussianPrimitives& current) const {
    if (fits_ == 0)
      current = fresh;
    else
      smooth_gaussians(fresh, s_.ce_sampling_smoothing, current);
  }

  PlannerSettings s_;
  EliteArchive<D> archive_;
  std::array<double, D> lo_{}, hi_{};
  std::size_t fits_ = 0;
};

/// SCERRT*: a Gaussian mixture over the state space. Each elite path is cut
/// into `scerrt_components` equal arc-length bins, with 4 points per bin at
/// equal spacing; component j is the ML Gaussian (plus the variance floor) of
/// all elites' points in bin j, so it covers that stretch of the elite routes
/// along the path and across them. Weights are equal; a sample picks a
/// component uniformly and draws from it (clamped into the bounds).
template <int D>
class StateCeSampler final : public CeSampler<D> {
 public:
  using State = std::array<double, D>;
  static constexpr int kPointsPerBin = 4;

  StateCeSampler(const PlannerSettings& s, const double* lo, const double* hi)
      : CeSampler<D>(s, lo, hi) {}

  bool draw(kernels::Rng& rng, State& x) override {
    if (!this->ready()) return false;
    if (!(rng.uniform() < this->s_.ce_sampling_share)) return false;
    const auto c = static_cast<std::size_t>(rng.below(comps_.size()));
    kernels::sample_gaussians(comps_[c], chol_[c], rng, x.data());
    this->clamp(x.data());
    return true;
  }

  /// Component j as a one-primitive distribution (mean, covariance).
  const std::vector<kernels::GaussianPrimitives>& components() const { return comps_; }

 private:
  void fit(const std::vector<const typename EliteArchive<D>::Entry*>& elite) override {
    const std::size_t K = this->s_.scerrt_components;
    std::vector<double> fractions;
    for (std::size_t j = 0; j < K; ++j)
      for (int i = 0; i < kPointsPerBin; ++i)
        fractions.push_back((static_cast<double>(j) + (i + 0.5) / kPointsPerBin) /
                            static_cast<double>(K));
    std::vector<std::vector<State>> pts;
    for (const auto* e : elite) pts.push_back(resample_polyline<D>(e->path, fractions));
    if (comps_.size() != K) comps_.assign(K, one_primitive());
    for (std::size_t j = 0; j < K; ++j) {
      std::vector<const double*> bin;
      for (const auto& p : pts)
        for (int i = 0; i < kPointsPerBin; ++i) bin.push_back(p[j * kPointsPerBin + i].data());
      kernels::GaussianPrimitives fresh = one_primitive();
      kernels::refit_gaussians(bin, this->min_var(), fresh);
      this->adopt(fresh, comps_[j]);
    }
    chol_.clear();
    for (const auto& c : comps_) chol_.push_back(kernels::cholesky_factors(c));
  }
  static kernels::GaussianPrimitives one_primitive() {
    kernels::GaussianPrimitives g;
    g.mean.push_back(Eigen::VectorXd::Zero(D));
    g.cov.push_back(Eigen::MatrixXd::Identity(D, D));
    return g;
  }

  std::vector<kernels::GaussianPrimitives> comps_;
  std::vector<std::vector<Eigen::MatrixXd>> chol_;
};

/// TCERRT*: a distribution over trajectories of `tcerrt_waypoints` = m
/// waypoints. Each elite path is resampled to m interior waypoints at arc-length
/// fractions j/(m+1); waypoint j gets the ML Gaussian (plus the variance floor)
/// of the elites' j-th waypoints (CE in trajectory space, as CARRT*(W)'s
/// CE_Extend). A trajectory is started with probability q = p/(m(1-p) + p), so
/// that a share p = ce_sampling_share of all samples comes from trajectories;
/// its m waypoints (clamped into the bounds) are then returned by m successive
/// draws, start to goal, each the x_rand of one ordinary RRT* iteration.
template <int D>
class TrajectoryCeSampler final : public CeSampler<D> {
 public:
  using State = std::array<double, D>;

  TrajectoryCeSampler(const PlannerSettings& s, const double* lo, const double* hi)
      : CeSampler<D>(s, lo, hi) {}

  bool draw(kernels::Rng& rng, State& x) override {
    if (!this->ready()) return false;
    const std::size_t m = this->s_.tcerrt_waypoints;
    if (next_ >= m) {
      const double p = this->s_.ce_sampling_share;
      const double q = p / (static_cast<double>(m) * (1 - p) + p);
      if (!(rng.uniform() < q)) return false;
      pending_.resize(m * D);
      kernels::sample_gaussians(g_, chol_, rng, pending_.data());
      next_ = 0;
    }
    std::copy(&pending_[next_ * D], &pending_[next_ * D] + D, x.begin());
    ++next_;
    this->clamp(x.data());
    return true;
  }

  /// Waypoint j's Gaussian is primitive j.
  const kernels::GaussianPrimitives& distribution() const { return g_; }

 private:
  void fit(const std::vector<const typename EliteArchive<D>::Entry*>& elite) override {
    const std::size_t m = this->s_.tcerrt_waypoints;
    std::vector<double> fractions;
    for (std::size_t j = 1; j <= m; ++j)
      fractions.push_back(static_cast<double>(j) / static_cast<double>(m + 1));
    std::vector<std::vector<double>> vecs;
    for (const auto* e : elite) {
      const auto pts = resample_polyline<D>(e->path, fractions);
      std::vector<double> v;
      for (const auto& p : pts) v.insert(v.end(), p.begin(), p.end());
      vecs.push_back(std::move(v));
    }
    std::vector<const double*> ptrs;
    for (const auto& v : vecs) ptrs.push_back(v.data());
    kernels::GaussianPrimitives fresh;
    for (std::size_t j = 0; j < m; ++j) {
      fresh.mean.push_back(Eigen::VectorXd::Zero(D));
      fresh.cov.push_back(Eigen::MatrixXd::Identity(D, D));
    }
    kernels::refit_gaussians(ptrs, this->min_var(), fresh);
    this->adopt(fresh, g_);
    chol_ = kernels::cholesky_factors(g_);
  }

  kernels::GaussianPrimitives g_;
  std::vector<Eigen::MatrixXd> chol_;
  std::vector<double> pending_;
  std::size_t next_ = std::numeric_limits<std::size_t>::max();  // no trajectory in progress
};

/// The sampler of `kind` (SCERRT* or TCERRT*), or null for the other planners.
/// `lo`, `hi`: the state box (D values each). `s` must be valid.
template <int D>
std::unique_ptr<CeSampler<D>> make_ce_sampler(PlannerKind kind, const PlannerSettings& s,
                                              const double* lo, const double* hi) {
  if (kind == PlannerKind::Scerrt) return std::make_unique<StateCeSampler<D>>(s, lo, hi);
  if (kind == PlannerKind::Tcerrt) return std::make_unique<TrajectoryCeSampler<D>>(s, lo, hi);
  return nullptr;
}

}  // namespace carrt
