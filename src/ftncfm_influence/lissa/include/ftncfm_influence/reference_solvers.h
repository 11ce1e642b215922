// Slow, explicit references the fast path is validated against: the dense Hessian and per-sample
// gradients of a small model, and conjugate gradient on Hessian-vector products.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

#include "ftncfm_influence/hessian_vector.h"
#include "ftncfm_influence/regression_problem.h"

namespace ftncfm::influence {

// Dense [P, P] Hessian of the objective on indices, built without hessian_vector_product:
// Gauss-Newton from the explicit per-output Jacobian rows, exact from gradient-of-gradient rows.
at::Tensor explicitHessian(const RegressionProblem& problem, const std::vector<int64_t>& indices,
                           HessianKind kind);

// [n, P] per-sample loss gradients, each sample on its own.
at::Tensor perSampleGradients(const RegressionProblem& problem,
                              const std::vector<int64_t>& indices);

struct ConjugateGradientResult {
  at::Tensor solution;
  int64_t iterations = 0;
  double relative_residual = 0.0;  // ||b - A x|| / ||b||
};

// Solves (H + damping I) x = b with H on indices (full batch); H must be PSD after damping.
// chunk_size > 0 forms each full-batch H x as the size-weighted sum of chunk HVPs (the same
// operator, since H is a mean over samples): memory of one chunk's graph, not of all samples.
ConjugateGradientResult conjugateGradient(const RegressionProblem& problem,
                                          const std::vector<int64_t>& indices, const at::Tensor& b,
                                          HessianKind kind, double damping, int64_t max_iterations,
                                          double tolerance, int64_t chunk_size = 0);

}  // namespace ftncfm::influence
