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

void refit_gaussians(const std::vector<const double*>& elites, double min_var, GaussianPrimitives& g) {
  const auto n = static_cast<double>(elites.size());
  std::size_t off = 0;
  for (std::size_t j = 0; j < g.mean.size(); ++j) {
    const auto k = g.mean[j].size();
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(k);
    for (const double* e : elites) mu += Eigen::Map<const Eigen::VectorXd>(e + off, k);
    mu /= n;
    Eigen::MatrixXd s = Eigen::MatrixXd::Zero(k, k);
    for (const double* e : elites) {
      const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(e + off, k) - mu;
      s += d * d.transpose();
    }
    s /= n;
    s.diagonal().array() += min_var;
    g.mean[j] = mu;
    g.cov[j] = s;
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
  std::size_t off = 0;
  for (std::size_t j = 0; j < g.mean.size(); ++j) {
    const auto k = g.mean[j].size();
    Eigen::VectorXd z(k);
    for (Eigen::Index i = 0; i < k; ++i) z[i] = rng.normal();
    Eigen::Map<Eigen::VectorXd>(out + off, k) = g.mean[j] + chol[j] * z;
    off += static_cast<std::size_t>(k);
  }
}

}  // namespace carrt::kernels
