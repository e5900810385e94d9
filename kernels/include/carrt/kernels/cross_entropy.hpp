#pragma once
// Cross-entropy distribution updates (paper eqs. 3-4): elite selection and the
// Gaussian refit of each primitive's mean and covariance.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "carrt/kernels/rng.hpp"

namespace carrt::kernels {

/// One Gaussian per primitive j: mean[j] (k) and covariance cov[j] (k x k),
/// where k is the parameter size of one primitive (a waypoint's dimension, or
/// 2 for a (control, duration) pair).
struct GaussianPrimitives {
  std::vector<Eigen::VectorXd> mean;
  std::vector<Eigen::MatrixXd> cov;
};

/// Indices of the `count` smallest scores (ties broken by index, so the choice is
/// deterministic); +inf scores are never selected. O(n log n).
std::vector<std::size_t> select_smallest(const std::vector<double>& scores, std::size_t count);

/// Refits mean and covariance of every primitive from the elite samples
/// (maximum-likelihood, eqs. 3-4). samples[e] holds the concatenated primitive
/// parameters of elite e (m * k values). A floor `min_var` is added to the
/// diagonal so the next sampling step never sees a singular matrix.
void refit_gaussians(const std::vector<const double*>& elites, std::size_t m, std::size_t k,
                     double min_var, GaussianPrimitives& out);

/// Draws one sample of all primitives: out[j*k + i]. Uses the Cholesky factor of
/// each covariance (computed once per iteration by `cholesky_factors`).
void sample_gaussians(const GaussianPrimitives& g, const std::vector<Eigen::MatrixXd>& chol,
                      Rng& rng, double* out);

std::vector<Eigen::MatrixXd> cholesky_factors(const GaussianPrimitives& g);

}  // namespace carrt::kernels
