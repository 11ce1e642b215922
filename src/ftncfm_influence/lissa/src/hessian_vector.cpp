#include "ftncfm_influence/hessian_vector.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "ftncfm_influence/influence_errors.h"
#include "torch_lite.h"

namespace ftncfm::influence {
namespace {

// Undefined gradients (parameters the outputs do not reach) become zeros.
at::Tensor flatGradient(std::vector<at::Tensor> grads, const std::vector<at::Tensor>& params) {
  for (size_t i = 0; i < grads.size(); ++i) {
    if (!grads[i].defined()) grads[i] = at::zeros_like(params[i]);
  }
  return flatten(grads);
}

at::Tensor randomUnitVector(int64_t n, uint64_t seed, const at::TensorOptions& options) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> values(static_cast<size_t>(n));
  for (auto& x : values) x = normal(rng);
  auto v = at::tensor(values, at::kDouble).to(options);
  return v / v.norm();
}

}  // namespace

at::Tensor outputJacobianVectorProduct(const RegressionProblem& problem, const at::Tensor& outputs,
                                       const at::Tensor& v) {
  // J^T w is linear in the dummy cotangent w, so differentiating <J^T w, v> by w gives J v.
  auto w = at::zeros_like(outputs).requires_grad_(true);
  auto vjp = torch::autograd::grad({outputs}, problem.params, {w}, /*retain_graph=*/true,
                                   /*create_graph=*/true, /*allow_unused=*/true);
  auto v_parts = unflatten(v.to(outputs.scalar_type()), problem.params);
  at::Tensor inner = at::zeros({}, outputs.options());
  for (size_t i = 0; i < vjp.size(); ++i) {
    if (vjp[i].defined()) inner = inner + (vjp[i] * v_parts[i]).sum();
  }
  if (!inner.requires_grad()) return at::zeros_like(outputs);  // no parameter reaches the outputs
  auto jv = torch::autograd::grad({inner}, {w}, {}, /*retain_graph=*/true, false, true)[0];
  return jv.defined() ? jv.detach() : at::zeros_like(outputs);
}

at::Tensor hessianVectorProduct(const RegressionProblem& problem, const at::Tensor& idx,
                                const at::Tensor& v, HessianKind kind) {
  auto outputs = problem.predict(idx);
  auto targets = problem.target(idx).to(outputs.scalar_type());
  at::Tensor hv;
  if (kind == HessianKind::kGaussNewton) {
    // Loss (1/(B k)) sum ||f - y||^2 has output Hessian 2/(B k) I: H_GN v = J^T (2/(B k)) J v.
    auto jv = outputJacobianVectorProduct(problem, outputs, v);
    const double factor = 2.0 / static_cast<double>(outputs.numel());
    hv = flatGradient(
        torch::autograd::grad({outputs}, problem.params, {jv * factor}, false, false, true),
        problem.params);
  } else {
    auto loss = at::mse_loss(outputs, targets);
    auto grads = torch::autograd::grad({loss}, problem.params, {}, true, true, true);
    auto v_parts = unflatten(v.to(outputs.scalar_type()), problem.params);
    at::Tensor inner = at::zeros({}, outputs.options());
    for (size_t i = 0; i < grads.size(); ++i) {
      if (grads[i].defined()) inner = inner + (grads[i] * v_parts[i]).sum();
    }
    if (inner.requires_grad()) {
      hv = flatGradient(torch::autograd::grad({inner}, problem.params, {}, false, false, true),
                        problem.params);
    } else {
      hv = at::zeros_like(v);  // loss linear in theta: zero Hessian
    }
  }
  hv = hv.detach().to(v.scalar_type());
  if (problem.l2 != 0.0) hv = hv + problem.l2 * v;
  return hv;
}

PowerIterationResult powerIteration(const RegressionProblem& problem, const at::Tensor& idx,
                                    HessianKind kind, int64_t max_iterations, uint64_t seed,
                                    double shift, double tolerance) {
  if (max_iterations <= 0)
    throw std::invalid_argument("power_iteration: max_iterations must be > 0");
  PowerIterationResult result;
  auto v = randomUnitVector(parameterCount(problem), seed, problem.params[0].options());
  double previous = 0.0;
  for (int64_t it = 1; it <= max_iterations; ++it) {
    auto w = hessianVectorProduct(problem, idx, v, kind) - shift * v;
    const double rayleigh = at::dot(v, w).item<double>();
    const double norm = w.norm().item<double>();
    if (!std::isfinite(rayleigh) || !std::isfinite(norm)) {
      throw NonFiniteError(
          "power iteration: Hessian-vector product is NaN/Inf: check the model outputs and the "
          "targets of the samples (NaN in the data?)");
    }
    result.eigenvalue = rayleigh;
    result.iterations = it;
    if (norm == 0.0) {  // v is in the null space: the dominant eigenvalue is 0 - shift ... or v was
      result.converged = true;  // unlucky; either way nothing larger is reachable from here
      break;
    }
    if (it > 1 && std::abs(rayleigh - previous) <= tolerance * std::abs(rayleigh)) {
      result.converged = true;
      break;
    }
    previous = rayleigh;
    v = w / norm;
  }
  return result;
}

SpectrumEstimate estimateSpectrum(const RegressionProblem& problem, const at::Tensor& idx,
                                  HessianKind kind, int64_t max_iterations, uint64_t seed) {
  if (max_iterations <= 0)
    throw std::invalid_argument("estimate_spectrum: max_iterations must be > 0");
  const auto float_options = problem.params[0].options();
  const int64_t steps = std::min(max_iterations, parameterCount(problem));
  // Lanczos with full reorthogonalization, basis kept in double.
  std::vector<at::Tensor> basis;
  std::vector<double> alpha, beta;
  auto q = randomUnitVector(parameterCount(problem), seed, float_options).to(at::kDouble);
  for (int64_t j = 0; j < steps; ++j) {
    auto w = hessianVectorProduct(problem, idx, q.to(float_options), kind).to(at::kDouble);
    const double a = at::dot(w, q).item<double>();
    if (!std::isfinite(a) || !at::isfinite(w).all().item<bool>()) {
      throw NonFiniteError(
          "estimate_spectrum: Hessian-vector product is NaN/Inf: check the model outputs and the "
          "targets of the samples (NaN in the data?)");
    }
    basis.push_back(q);
    alpha.push_back(a);
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& b : basis) w = w - at::dot(w, b) * b;
    }
    const double b = w.norm().item<double>();
    if (j + 1 == steps || b <= 1e-10 * std::abs(a)) break;  // Krylov space exhausted
    beta.push_back(b);
    q = w / b;
  }
  const auto k = static_cast<int64_t>(alpha.size());
  auto t = at::zeros({k, k}, at::kDouble);
  for (int64_t i = 0; i < k; ++i) {
    t[i][i] = alpha[static_cast<size_t>(i)];
    if (i + 1 < k) t[i][i + 1] = t[i + 1][i] = beta[static_cast<size_t>(i)];
  }
  auto ritz = at::linalg_eigvalsh(t);
  SpectrumEstimate estimate;
  estimate.lambda_min = ritz.min().item<double>();
  estimate.lambda_max = ritz.max().item<double>();
  return estimate;
}

}  // namespace ftncfm::influence
