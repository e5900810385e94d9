#include "carrt/kernels/cross_entropy.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace carrt::kernels {

std::vector<std::size_t> select_smallest(const std::vector<double>& scores, std::size_t count) {
  std::vector<std::size_t> idx;
  idx.reserve(scores.size());
  for (std::size_t i = 0; i < scores.size(); ++i)
    if (std::isfinite(scores[i])) idx.push_back(i);
  count = std::min(count, idx.size());
  std::partial_sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(count), idx.end(),
                    [&](std::size_t a, std::size_t b) {
                      return scores[a] < scores[b] || (scores[a] == scores[b] && a < b);
                    });
  idx.resize(count);
  return idx;
}

void refit_gaussians(const std::vector<const double*>& elites, double min_var,
                     GaussianPrimitives& g) {
  // In place and without temporaries: this runs between two parallel CE
  // evaluations while the other workers wait, once per CE iteration.
  const auto n = static_cast<double>(elites.size());
  std::size_t off = 0;
  for (std::size_t j = 0; j < g.mean.size(); ++j) {
    const auto k = g.mean[j].size();
    Eigen::VectorXd& mu = g.mean[j];
    Eigen::MatrixXd& s = g.cov[j];
    s.resize(k, k);
    for (Eigen::Index a = 0; a < k; ++a) {
      double sum = 0;
      for (const double* e : elites) sum += e[off + static_cast<std::size_t>(a)];
      mu[a] = sum / n;
    }
    for (Eigen::Index a = 0; a < k; ++a) {
      for (Eigen::Index b = 0; b <= a; ++b) {
        double sum = 0;
        for (const double* e : elites)
          sum += (e[off + static_cast<std::size_t>(a)] - mu[a]) *
                 (e[off + static_cast<std::size_t>(b)] - mu[b]);
        s(a, b) = s(b, a) = sum / n;
      }
      s(a, a) += min_var;
    }
    off += static_cast<std::size_t>(k);
  }
}

std::size_t parameter_count(const GaussianPrimitives& g) {
  std::size_t n = 0;
  for (const auto& m : g.mean) n += static_cast<std::size_t>(m.size());
  return n;
}

std::vector<Eigen::MatrixXd> cholesky_factors(const GaussianPrimitives& g) {
  std::vector<Eigen::MatrixXd> out;
  out.reserve(g.cov.size());
  for (const auto& c : g.cov) {
    Eigen::LLT<Eigen::MatrixXd> llt(c);
    if (llt.info() == Eigen::Success) {
      out.emplace_back(llt.matrixL());
    } else {  // not positive definite after rounding: fall back to the diagonal
      out.emplace_back(c.diagonal().cwiseMax(0.0).cwiseSqrt().asDiagonal());
    }
  }
  return out;
}

void sample_gaussians(const GaussianPrimitives& g, const std::vector<Eigen::MatrixXd>& chol,
                      Rng& rng, double* out) {
  // mean + L z with L lower triangular; no temporaries (this runs for every CE
  // sample, inside the parallel evaluation).
  constexpr Eigen::Index kStack = 16;
  std::size_t off = 0;
  for (std::size_t j = 0; j < g.mean.size(); ++j) {
    const auto k = g.mean[j].size();
    double stack[kStack];
    std::vector<double> heap(k > kStack ? static_cast<std::size_t>(k) : 0);
    double* z = k > kStack ? heap.data() : stack;
    for (Eigen::Index i = 0; i < k; ++i) z[i] = rng.normal();
    const Eigen::MatrixXd& l = chol[j];
    for (Eigen::Index r = 0; r < k; ++r) {
      double lz = 0;
      for (Eigen::Index c = 0; c <= r; ++c) lz += l(r, c) * z[c];
      out[off + static_cast<std::size_t>(r)] = g.mean[j][r] + lz;
    }
    off += static_cast<std::size_t>(k);
  }
}

}  // namespace carrt::kernels
