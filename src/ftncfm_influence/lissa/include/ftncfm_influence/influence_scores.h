// Per-sample directional derivatives g_i^T u of the loss (Score_base with u = s_val, plain gradient
// dot products with u = g_test), batched, in chunks aligned to a global grid so that sharded
// scoring reproduces single-process scoring bit for bit.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

#include "ftncfm_influence/regression_problem.h"
#include "ftncfm_influence/scoring_options.h"

namespace ftncfm::influence {

// g_i^T direction for every sample in indices (order kept), with g_i = grad_theta L_i and
// L_i = (1/k)||f_i - y_i||^2: computed as (2/k) (f_i - y_i)^T (J_i direction), where J_i direction
// comes from one pass per chunk by options.method (no per-sample gradients). kCentralDifference
// moves problem.params for the call (restored bit for bit on return, also on a throw): do not use
// the problem from another thread meanwhile.
std::vector<double> directionalDerivatives(const RegressionProblem& problem,
                                           const at::Tensor& direction,
                                           const std::vector<int64_t>& indices,
                                           const ScoringOptions& options = {});

// Stage 2's plain dot products g_test^T g_i, g_test the mean loss gradient over test_indices.
std::vector<double> gradientDotProducts(const RegressionProblem& problem,
                                        const std::vector<int64_t>& test_indices,
                                        const std::vector<int64_t>& sample_indices,
                                        const ScoringOptions& options = {});

// [begin, end) positions of one shard of a list of n samples.
struct Shard {
  int64_t begin = 0;
  int64_t end = 0;
};

// Splits n samples into at most n_shards contiguous shards of whole chunks (balanced by chunk
// count), so directional_derivatives on each shard's sub-list agrees bitwise with the whole list.
std::vector<Shard> planShards(int64_t n, int64_t n_shards, int64_t chunk_size);

}  // namespace ftncfm::influence
