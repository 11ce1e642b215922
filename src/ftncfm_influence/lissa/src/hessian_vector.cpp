#include "ftncfm_influence/hessian_vector.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "ftncfm_influence/influence_errors.h"
#include "parameter_shift.h"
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

// One forward-mode level; exiting clears every tangent set in it (also on a throw).
class DualLevel {
 public:
  DualLevel() : level_(torch::autograd::forward_ad::enter_dual_level()) {}
  ~DualLevel() { torch::autograd::forward_ad::exit_dual_level(level_); }
  DualLevel(const DualLevel&) = delete;
  DualLevel& operator=(const DualLevel&) = delete;
  uint64_t level() const { return level_; }

 private:
  uint64_t level_;
};

at::Tensor innerProduct(const std::vector<at::Tensor>& parts, const std::vector<at::Tensor>& v,
                        const at::TensorOptions& options) {
  at::Tensor inner = at::zeros({}, options);
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].defined()) inner = inner + (parts[i] * v[i]).sum();
  }
  return inner;
}

// J v for every v of vs by differences of plain forward passes (no graph). Forward difference:
// f(theta + h v) here, minus f(theta) (the caller's graph outputs) later; central: the whole
// quotient. Run before the caller's graph is built: the parameters move in place and are put
// back bit for bit, which would invalidate a graph that saved them.
std::vector<at::Tensor> differenceJvps(const RegressionProblem& problem, const at::Tensor& idx,
                                       const std::vector<at::Tensor>& vs,
                                       const HessianProduct& product, std::vector<double>& steps) {
  at::NoGradGuard no_grad;
  std::vector<at::Tensor> parts(vs.size());
  steps.assign(vs.size(), 0.0);
  ParameterShift shift(problem);
  for (size_t t = 0; t < vs.size(); ++t) {
    if (at::count_nonzero(vs[t]).item<int64_t>() == 0) continue;  // J 0 = 0, no step
    steps[t] = shift.step(vs[t], product.jvp_relative_step);
    shift.moveTo(vs[t], steps[t]);
    parts[t] = problem.predict(idx).detach();
    if (product.jvp == GaussNewtonJvp::kCentralDifference) {
      shift.moveTo(vs[t], -steps[t]);
      parts[t] = (parts[t] - problem.predict(idx)) / (2.0 * steps[t]);
    }
  }
  return parts;  // the shift's exit puts theta back
}

}  // namespace

ProductGraph::ProductGraph(const RegressionProblem& problem, const at::Tensor& idx,
                           HessianKind kind)
    : problem_(problem), idx_(idx), kind_(kind), outputs_(problem.predict(idx)) {
  if (kind_ == HessianKind::kExact) {
    auto targets = problem.target(idx).to(outputs_.scalar_type());
    auto loss = at::mse_loss(outputs_, targets);
    loss_gradient_ = torch::autograd::grad({loss}, problem.params, {}, true, true, true);
  }
}

at::Tensor ProductGraph::apply(const at::Tensor& v, const at::Tensor& jv, bool keep_graph) const {
  at::Tensor hv;
  if (kind_ == HessianKind::kGaussNewton) {
    // Loss (1/(B k)) sum ||f - y||^2 has output Hessian 2/(B k) I: H_GN v = J^T (2/(B k)) J v,
    // J v by forward mode (cheaper than the double-backward trick) or by differences, J^T by
    // the shared graph.
    const double factor = 2.0 / static_cast<double>(outputs_.numel());
    const at::Tensor tangent =
        jv.defined() ? jv : forwardJacobianVectorProduct(problem_, idx_, v).jv;
    hv = flatGradient(torch::autograd::grad({outputs_}, problem_.params, {tangent * factor},
                                            keep_graph, false, true),
                      problem_.params);
  } else {
    const auto inner =
        innerProduct(loss_gradient_, unflatten(v.to(outputs_.scalar_type()), problem_.params),
                     outputs_.options());
    hv = inner.requires_grad() ? flatGradient(torch::autograd::grad({inner}, problem_.params, {},
                                                                    keep_graph, false, true),
                                              problem_.params)
                               : at::zeros_like(v);  // loss linear in theta: zero Hessian
  }
  hv = hv.detach().to(v.scalar_type());
  return problem_.l2 != 0.0 ? hv + problem_.l2 * v : hv;
}

HessianProduct hessianProductOf(const LissaParams& params) {
  HessianProduct product(params.hessian);
  product.jvp = params.gauss_newton_jvp;
  product.jvp_relative_step = params.jvp_relative_step;
  return product;
}

at::Tensor outputJacobianVectorProduct(const RegressionProblem& problem, const at::Tensor& outputs,
                                       const at::Tensor& v) {
  // J^T w is linear in the dummy cotangent w, so differentiating <J^T w, v> by w gives J v.
  auto w = at::zeros_like(outputs).requires_grad_(true);
  auto vjp = torch::autograd::grad({outputs}, problem.params, {w}, /*retain_graph=*/true,
                                   /*create_graph=*/true, /*allow_unused=*/true);
  const auto inner =
      innerProduct(vjp, unflatten(v.to(outputs.scalar_type()), problem.params), outputs.options());
  if (!inner.requires_grad()) return at::zeros_like(outputs);  // no parameter reaches the outputs
  auto jv = torch::autograd::grad({inner}, {w}, {}, /*retain_graph=*/true, false, true)[0];
  return jv.defined() ? jv.detach() : at::zeros_like(outputs);
}

OutputsAndTangent forwardJacobianVectorProduct(const RegressionProblem& problem,
                                               const at::Tensor& idx, const at::Tensor& v) {
  at::NoGradGuard no_grad;  // forward-mode AD does not need the graph
  DualLevel dual;
  const auto dtype = problem.params.front().scalar_type();
  const auto tangents = unflatten(v.detach().to(dtype), problem.params);
  for (size_t i = 0; i < tangents.size(); ++i) {
    problem.params[i]._set_fw_grad(tangents[i], dual.level(), /*is_inplace_op=*/false);
  }
  const auto outputs = problem.predict(idx);
  const auto& tangent = outputs._fw_grad(dual.level());
  OutputsAndTangent result;
  // Copies: the level's exit clears the tangents, and a primal returned from a dual level must
  // not keep the level's view.
  result.jv = tangent.defined() ? tangent.clone() : at::zeros_like(outputs);
  result.outputs = outputs.detach().clone();
  return result;
}

std::vector<at::Tensor> hessianVectorProducts(const RegressionProblem& problem,
                                              const at::Tensor& idx,
                                              const std::vector<at::Tensor>& vs,
                                              const HessianProduct& product) {
  std::vector<at::Tensor> products;
  if (vs.empty()) return products;
  const bool difference =
      product.kind == HessianKind::kGaussNewton && product.jvp != GaussNewtonJvp::kForwardMode;
  std::vector<double> steps;
  std::vector<at::Tensor> differences;
  if (difference) differences = differenceJvps(problem, idx, vs, product, steps);
  const ProductGraph graph(problem, idx, product.kind);
  for (size_t t = 0; t < vs.size(); ++t) {
    at::Tensor jv;  // undefined: forward mode, taken by the graph
    if (difference && !differences[t].defined()) {
      jv = at::zeros_like(graph.outputs());  // v = 0
    } else if (difference && product.jvp == GaussNewtonJvp::kForwardDifference) {
      jv = (differences[t] - graph.outputs().detach()) / steps[t];
    } else if (difference) {
      jv = differences[t];  // central: already the quotient
    }
    products.push_back(graph.apply(vs[t], jv, /*keep_graph=*/t + 1 < vs.size()));
  }
  return products;
}

at::Tensor hessianVectorProduct(const RegressionProblem& problem, const at::Tensor& idx,
                                const at::Tensor& v, const HessianProduct& product) {
  return hessianVectorProducts(problem, idx, {v}, product).front();
}

PowerIterationResult powerIteration(const RegressionProblem& problem, const at::Tensor& idx,
                                    HessianKind kind, int64_t max_iterations, uint64_t seed,
                                    double shift, double tolerance) {
  if (max_iterations <= 0)
    throw std::invalid_argument("power_iteration: max_iterations must be > 0");
  PowerIterationResult result;
  auto v = randomUnitVector(parameterCount(problem), seed, problem.params[0].options());
  // The samples stay fixed: one graph serves every step.
  const ProductGraph graph(problem, idx, kind);
  double previous = 0.0;
  for (int64_t it = 1; it <= max_iterations; ++it) {
    auto w = graph.apply(v, {}, /*keep_graph=*/true) - shift * v;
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
  const ProductGraph graph(problem, idx, kind);  // fixed samples: one graph for every step
  for (int64_t j = 0; j < steps; ++j) {
    auto w = graph.apply(q.to(float_options), {}, /*keep_graph=*/true).to(at::kDouble);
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
