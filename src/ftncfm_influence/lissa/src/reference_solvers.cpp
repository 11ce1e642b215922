#include "ftncfm_influence/reference_solvers.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "torch_lite.h"

namespace ftncfm::influence {
namespace {

at::Tensor flatGrad(const at::Tensor& output, const std::vector<at::Tensor>& params,
                    bool create_graph) {
  auto grads = torch::autograd::grad({output}, params, {}, true, create_graph, true);
  for (size_t i = 0; i < grads.size(); ++i) {
    if (!grads[i].defined()) grads[i] = at::zeros_like(params[i]);
  }
  return flatten(grads);
}

}  // namespace

at::Tensor explicitHessian(const RegressionProblem& problem, const std::vector<int64_t>& indices,
                           HessianKind kind) {
  validateProblem(problem);
  const auto p = parameterCount(problem);
  auto idx = indexTensor(indices);
  auto outputs = problem.predict(idx);
  at::Tensor h;
  if (kind == HessianKind::kGaussNewton) {
    auto flat_outputs = outputs.reshape({-1});
    std::vector<at::Tensor> rows;
    for (int64_t r = 0; r < flat_outputs.numel(); ++r) {
      rows.push_back(flatGrad(flat_outputs[r], problem.params, false).detach());
    }
    auto jacobian = at::stack(rows).to(at::kDouble);
    h = jacobian.t().mm(jacobian) * (2.0 / static_cast<double>(flat_outputs.numel()));
  } else {
    auto loss = at::mse_loss(outputs, problem.target(idx).to(outputs.scalar_type()));
    auto g = flatGrad(loss, problem.params, true);
    std::vector<at::Tensor> rows;
    for (int64_t r = 0; r < p; ++r) {
      rows.push_back(g[r].requires_grad() ? flatGrad(g[r], problem.params, false).detach()
                                          : at::zeros({p}, g.options()));
    }
    h = at::stack(rows).to(at::kDouble);
  }
  return h + problem.l2 * at::eye(p, at::kDouble);
}

at::Tensor perSampleGradients(const RegressionProblem& problem,
                              const std::vector<int64_t>& indices) {
  std::vector<at::Tensor> rows;
  for (auto i : indices) {
    auto loss = meanLoss(problem, indexTensor({i}));
    rows.push_back(flatGrad(loss, problem.params, false).detach());
  }
  return at::stack(rows);
}

ConjugateGradientResult conjugateGradient(const RegressionProblem& problem,
                                          const std::vector<int64_t>& indices, const at::Tensor& b,
                                          HessianKind kind, double damping, int64_t max_iterations,
                                          double tolerance, int64_t chunk_size) {
  const auto n = static_cast<int64_t>(indices.size());
  if (chunk_size <= 0 || chunk_size > n) chunk_size = n;
  std::vector<at::Tensor> chunks;
  for (int64_t begin = 0; begin < n; begin += chunk_size) {
    const auto end = std::min(n, begin + chunk_size);
    chunks.push_back(
        indexTensor(std::vector<int64_t>(indices.begin() + begin, indices.begin() + end)));
  }
  auto apply = [&](const at::Tensor& x) {
    auto hx = at::zeros_like(x);
    for (const auto& idx : chunks) {
      hx.add_(hessianVectorProduct(problem, idx, x, kind),
              static_cast<double>(idx.size(0)) / static_cast<double>(n));
    }
    return hx + damping * x;
  };
  ConjugateGradientResult result;
  const double b_norm = b.norm().item<double>();
  auto x = at::zeros_like(b);
  auto r = b.clone();
  auto d = r.clone();
  double rr = at::dot(r, r).item<double>();
  for (int64_t it = 0; it < max_iterations && std::sqrt(rr) > tolerance * b_norm; ++it) {
    auto ad = apply(d);
    const double curvature = at::dot(d, ad).item<double>();
    if (!(curvature > 0.0)) {
      throw std::runtime_error(
          "conjugate_gradient: operator is not positive definite along a "
          "search direction (raise the damping)");
    }
    const double alpha = rr / curvature;
    x = x + alpha * d;
    r = r - alpha * ad;
    const double rr_next = at::dot(r, r).item<double>();
    d = r + (rr_next / rr) * d;
    rr = rr_next;
    result.iterations = it + 1;
  }
  result.solution = x;
  // The recurrence residual drifts in float: report the true one.
  result.relative_residual = (b - apply(x)).norm().item<double>() / b_norm;
  return result;
}

}  // namespace ftncfm::influence
