#include "ftncfm_influence/influence_scores.h"

#include <memory>
#include <stdexcept>
#include <string>

#include "ftncfm_influence/hessian_vector.h"
#include "parameter_shift.h"
#include "torch_lite.h"

namespace ftncfm::influence {

std::vector<double> directionalDerivatives(const RegressionProblem& problem,
                                           const at::Tensor& direction,
                                           const std::vector<int64_t>& indices,
                                           const ScoringOptions& options) {
  validateProblem(problem);
  validateScoringOptions(options);
  if (!direction.defined() || direction.dim() != 1 ||
      direction.numel() != parameterCount(problem)) {
    throw std::invalid_argument("directional_derivatives: direction must be a flat vector of " +
                                std::to_string(parameterCount(problem)) + " entries");
  }
  std::vector<double> scores;
  scores.reserve(indices.size());
  const auto n = static_cast<int64_t>(indices.size());
  const bool difference = options.method == ScoringMethod::kCentralDifference;
  if (difference && at::count_nonzero(direction).item<int64_t>() == 0) {
    return std::vector<double>(indices.size(), 0.0);  // no step along a zero direction
  }
  std::unique_ptr<ParameterShift> shift;
  if (difference) shift = std::make_unique<ParameterShift>(problem);
  const double step = difference ? shift->step(direction, options.relative_step) : 0.0;
  for (int64_t begin = 0; begin < n; begin += options.chunk_size) {
    const int64_t end = std::min(n, begin + options.chunk_size);
    auto idx = indexTensor(std::vector<int64_t>(indices.begin() + begin, indices.begin() + end));
    at::Tensor outputs, jv;
    if (options.method == ScoringMethod::kExact) {
      auto attached = problem.predict(idx);
      jv = outputJacobianVectorProduct(problem, attached, direction);
      outputs = attached.detach();
    } else if (options.method == ScoringMethod::kForward) {
      auto forward = forwardJacobianVectorProduct(problem, idx, direction);
      outputs = forward.outputs;
      jv = forward.jv;
    } else {
      at::NoGradGuard no_grad;
      shift->moveTo(direction, +step);
      const auto plus = problem.predict(idx).to(at::kDouble);
      shift->moveTo(direction, -step);
      const auto minus = problem.predict(idx).to(at::kDouble);
      // The midpoint stands in for f(theta): the same O(h^2) as the difference, one pass fewer.
      outputs = (plus + minus) * 0.5;
      jv = (plus - minus) / (2.0 * step);
    }
    auto residual = outputs - problem.target(idx).to(outputs.scalar_type());
    // dL_i = (2/k) (f_i - y_i)^T (J_i u): a per-row reduction, independent of the other rows.
    auto chunk = ((residual * jv).sum(1) * (2.0 / static_cast<double>(outputs.size(1))))
                     .to(at::kDouble)
                     .contiguous();
    const double* data = chunk.data_ptr<double>();
    scores.insert(scores.end(), data, data + chunk.numel());
  }
  return scores;
}

std::vector<double> gradientDotProducts(const RegressionProblem& problem,
                                        const std::vector<int64_t>& test_indices,
                                        const std::vector<int64_t>& sample_indices,
                                        const ScoringOptions& options) {
  auto g_test = meanLossGradient(problem, test_indices, options.chunk_size);
  return directionalDerivatives(problem, g_test, sample_indices, options);
}

std::vector<Shard> planShards(int64_t n, int64_t n_shards, int64_t chunk_size) {
  if (n < 0 || n_shards <= 0 || chunk_size <= 0) {
    throw std::invalid_argument("plan_shards: need n >= 0, n_shards > 0, chunk_size > 0");
  }
  const int64_t chunks = (n + chunk_size - 1) / chunk_size;
  const int64_t used = std::min(n_shards, chunks);
  std::vector<Shard> shards;
  int64_t chunk = 0;
  for (int64_t s = 0; s < used; ++s) {
    const int64_t count = chunks / used + (s < chunks % used ? 1 : 0);
    shards.push_back({chunk * chunk_size, std::min(n, (chunk + count) * chunk_size)});
    chunk += count;
  }
  return shards;
}

}  // namespace ftncfm::influence
