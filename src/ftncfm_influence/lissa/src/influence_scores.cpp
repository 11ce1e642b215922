#include "ftncfm_influence/influence_scores.h"

#include <memory>
#include <stdexcept>
#include <string>

#include "ftncfm_influence/hessian_vector.h"
#include "torch_lite.h"

namespace ftncfm::influence {

namespace {

// problem.params moved to theta + t u for the central difference, put back bit for bit on exit.
class ParameterShift {
 public:
  ParameterShift(const RegressionProblem& problem, const at::Tensor& u, double step)
      : params_(problem.params), theta_(flatten(problem.params).detach().clone()),
        u_(u.detach().to(theta_.scalar_type())), step_(step) {}
  ~ParameterShift() { load(theta_); }
  ParameterShift(const ParameterShift&) = delete;
  ParameterShift& operator=(const ParameterShift&) = delete;
  void moveTo(double sign) { load(theta_ + (sign * step_) * u_); }

 private:
  void load(const at::Tensor& flat) {
    at::NoGradGuard no_grad;
    const auto parts = unflatten(flat, params_);
    for (size_t i = 0; i < parts.size(); ++i) params_[i].copy_(parts[i]);
  }
  std::vector<at::Tensor> params_;
  at::Tensor theta_, u_;
  double step_;
};

// h with h ||u|| = relative_step x ||theta||: the step moves the parameters by a fixed fraction of
// their scale whatever the length of u (||theta|| = 0: a unit scale).
double centralDifferenceStep(const RegressionProblem& problem, const at::Tensor& u,
                             double relative_step) {
  const double theta_norm = flatten(problem.params).detach().to(at::kDouble).norm().item<double>();
  const double u_norm = u.detach().to(at::kDouble).norm().item<double>();
  return relative_step * (theta_norm > 0.0 ? theta_norm : 1.0) / u_norm;
}

}  // namespace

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
  const double step = difference ? centralDifferenceStep(problem, direction, options.relative_step)
                                 : 0.0;
  std::unique_ptr<ParameterShift> shift;
  if (difference) shift = std::make_unique<ParameterShift>(problem, direction, step);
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
      shift->moveTo(+1.0);
      const auto plus = problem.predict(idx).to(at::kDouble);
      shift->moveTo(-1.0);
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
