#pragma once
// Cross-entropy distribution updates (paper eqs. 3-4): elite selection and the
// Gaussian refit of each primitive's mean and covariance.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "carrt/kernels/rng.hpp"

namespace carrt::kernels {

/// One Gaussian per primitive j: mean[j] (k_j) and covariance cov[j] (k_j x k_j),
/// where k_j is the parameter size of primitive j (a waypoint's dimension, 2 for
/// a (control, duration) pair, 1 for an initial heading). A sample is the
/// concatenation of all primitives' parameters.
struct GaussianPrimitives {
  std::vector<Eigen::VectorXd> mean;
  std::vector<Eigen::MatrixXd> cov;
};

/// Indices of the `count` smallest scores (ties broken by index, so the choice is
/// deterministic); +inf scores are never selected. O(n log n).
std::vector<std::size_t> select_smallest(const std::vector<double>& scores, std::size_t count);

/// Refits mean and covariance of every primitive of `g` from the elite samples
/// (maximum-likelihood, eqs. 3-4); elites[e] points at the concatenated
/// parameters of elite e. A floor `min_var` is added to the diagonal so the
/// next sampling step never sees a singular matrix.
void refit_gaussians(const std::vector<const double*>& elites, double min_var,
                     GaussianPrimitives& g);

/// Total parameter count of one sample.
std::size_t parameter_count(const GaussianPrimitives& g);

/// Draws one sample of all primitives: out[j*k + i]. Uses the Cholesky factor of
/// each covariance (computed once per iteration by `cholesky_factors`).
void sample_gaussians(const GaussianPrimitives& g, const std::vector<Eigen::MatrixXd>& chol,
                      Rng& rng, double* out);

std::vector<Eigen::MatrixXd> cholesky_factors(const GaussianPrimitives& g);

}  // namespace carrt::kernels
