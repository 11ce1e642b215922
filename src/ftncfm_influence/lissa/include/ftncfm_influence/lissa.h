// LiSSA (Agarwal et al.; the Koh & Liang recursion) for s = (H + d s I)^-1 v without forming H.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_influence/hessian_vector.h"
#include "ftncfm_influence/influence_errors.h"
#include "ftncfm_influence/lissa_params.h"
#include "ftncfm_influence/regression_problem.h"

namespace ftncfm::influence {

struct LissaResult {
  at::Tensor solution;  // flat, approximately (H + effective_damping I)^-1 v
  double scale = 0.0;
  double damping = 0.0;            // d actually used (raised for an indefinite exact Hessian)
  double effective_damping = 0.0;  // d * s
  double lambda_max = 0.0;         // estimates; NaN where the scale was given and none was needed
  double lambda_min = 0.0;
  std::vector<std::vector<double>> residuals;  // per repeat, ||h_j - h_{j-1}|| per step j = 1..J
  double seconds = 0.0;
  double scale_seconds = 0.0;  // of seconds, the part spent resolving the scale (power iteration)
};

// The scale and the damping of params for problem (auto scale / raised damping resolved); throws
// std::invalid_argument on bad parameters.
LissaResult resolveLissaScale(const RegressionProblem& problem,
                              const std::vector<int64_t>& train_indices, const LissaParams& params);

// train_indices: the samples whose objective's Hessian is inverted (empty = all samples).
LissaResult lissaInverseHvp(const RegressionProblem& problem, const at::Tensor& v,
                            const std::vector<int64_t>& train_indices, const LissaParams& params);

// (H + d s I)^-1 v for every v of vs at once (one per task): one scale estimate shared by all, and
// at every step one minibatch H_j applied to every vector (hessianVectorProducts). Result t is
// bitwise equal to lissaInverseHvp(problem, vs[t], train_indices, params) (the same seed, hence the
// same scale and minibatches), except `seconds`, which is the whole call's.
std::vector<LissaResult> lissaInverseHvps(const RegressionProblem& problem,
                                          const std::vector<at::Tensor>& vs,
                                          const std::vector<int64_t>& train_indices,
                                          const LissaParams& params);

}  // namespace ftncfm::influence
