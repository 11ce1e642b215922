// LiSSA (Agarwal et al.; the Koh & Liang recursion) for s = (H + d s I)^-1 v without forming H.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_influence/hessian_vector.h"
#include "ftncfm_influence/influence_errors.h"
#include "ftncfm_influence/regression_problem.h"

namespace ftncfm::influence {

// h_0 = v;  h_j = v + (1 - d) h_{j-1} - H_j h_{j-1} / s;  result h_J / s, averaged over repeats.
// H_j is the Hessian on a fresh seeded minibatch. The fixed point is (H + d s I)^-1 v: the
// EFFECTIVE damping is d * s (in units of the Hessian's eigenvalues), not d.
struct LissaParams {
  int64_t depth = 50;              // J, recursion steps per repeat
  double damping = 0.01;           // d, dimensionless; effective damping = d * s
  int64_t minibatch_size = 32;     // samples per H_j; >= training set size means full-batch H
  int64_t repeats = 1;             // R, independent recursions averaged
  double scale = 0.0;              // s; 0 = auto: scale_margin * lambda_max(H)
  double scale_margin = 1.5;       // auto scale: minibatch H_j may exceed the full-batch lambda_max
  int64_t power_iterations = 20;   // max power-iteration steps per eigenvalue estimate
  int64_t power_batch_size = 256;  // samples of the Hessian that power iteration probes
  HessianKind hessian = HessianKind::kGaussNewton;
  // Exact Hessian only: raise d so that d * s >= indefinite_margin * |lambda_min| when lambda_min <
  // 0 (else the recursion diverges); false throws instead.
  bool raise_damping_for_indefinite = true;
  double indefinite_margin = 1.5;
  double divergence_factor = 10.0;  // divergence: residual > factor * running minimum ...
  int64_t divergence_patience = 5;  // ... for this many consecutive steps
  uint64_t seed = 0;
};

struct LissaResult {
  at::Tensor solution;  // flat, approximately (H + effective_damping I)^-1 v
  double scale = 0.0;
  double damping = 0.0;            // d actually used (raised for an indefinite exact Hessian)
  double effective_damping = 0.0;  // d * s
  double lambda_max = 0.0;         // estimates; NaN where the scale was given and none was needed
  double lambda_min = 0.0;
  std::vector<std::vector<double>> residuals;  // per repeat, ||h_j - h_{j-1}|| per step j = 1..J
  double seconds = 0.0;
};

// The scale and the damping of params for problem (auto scale / raised damping resolved); throws
// std::invalid_argument on bad parameters.
LissaResult resolve_lissa_scale(const RegressionProblem& problem,
                                const std::vector<int64_t>& train_indices,
                                const LissaParams& params);

// train_indices: the samples whose objective's Hessian is inverted (empty = all samples).
LissaResult lissa_inverse_hvp(const RegressionProblem& problem, const at::Tensor& v,
                              const std::vector<int64_t>& train_indices, const LissaParams& params);

}  // namespace ftncfm::influence
