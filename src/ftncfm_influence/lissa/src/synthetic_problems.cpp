#include "ftncfm_influence/synthetic_problems.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "torch_lite.h"

namespace ftncfm::influence {
namespace {

at::Tensor randn(at::IntArrayRef sizes, at::Generator& gen) {
  return at::randn(sizes, gen, at::kFloat);
}

// Linear layers with fan-in scaled normal weights.
std::vector<at::Tensor> mlpWeights(const std::vector<int64_t>& widths, at::Generator& gen) {
  std::vector<at::Tensor> params;
  for (size_t l = 0; l + 1 < widths.size(); ++l) {
    const double std = 1.0 / std::sqrt(static_cast<double>(widths[l]));
    params.push_back(randn({widths[l + 1], widths[l]}, gen) * std);
    params.push_back(randn({widths[l + 1]}, gen) * 0.1);
  }
  return params;
}

// params[first ..] as an MLP with tanh between layers.
at::Tensor mlpForward(const std::vector<at::Tensor>& params, size_t first, at::Tensor x) {
  for (size_t l = first; l < params.size(); l += 2) {
    x = at::linear(x, params[l], params[l + 1]);
    if (l + 2 < params.size()) x = at::tanh(x);
  }
  return x;
}

std::vector<at::Tensor> as_leaves(std::vector<at::Tensor> params) {
  for (auto& p : params) p = p.detach().clone().requires_grad_(true);
  return params;
}

SyntheticProblem assemble(
    at::Tensor inputs, at::Tensor targets, std::vector<at::Tensor> params,
    std::function<at::Tensor(const std::vector<at::Tensor>&, const at::Tensor&)> forward,
    int64_t n_train, std::string description) {
  SyntheticProblem s;
  s.inputs = inputs;
  s.targets = targets;
  s.problem.params = std::move(params);
  const auto leaves = s.problem.params;  // shares storage with problem.params
  s.problem.predict = [inputs, leaves, forward](const at::Tensor& idx) {
    return forward(leaves, inputs.index_select(0, idx));
  };
  s.problem.target = [targets](const at::Tensor& idx) { return targets.index_select(0, idx); };
  s.problem.size = inputs.size(0);
  s.train = allIndices(n_train);
  for (int64_t i = n_train; i < s.problem.size; ++i) s.validation.push_back(i);
  s.description = std::move(description);
  return s;
}

}  // namespace

SyntheticProblem makeMlpProblem(const MlpSpec& spec) {
  at::NoGradGuard no_grad;
  auto gen = at::detail::createCPUGenerator(spec.seed);
  std::vector<int64_t> widths{spec.inputs};
  widths.insert(widths.end(), spec.hidden.begin(), spec.hidden.end());
  widths.push_back(spec.outputs);
  const int64_t n = spec.train_samples + spec.validation_samples;
  auto x = randn({n, spec.inputs}, gen);
  auto teacher = mlpWeights(widths, gen);
  for (auto& w : teacher) w = w * 2.0;  // a teacher with curvature the student must learn
  auto y = mlpForward(teacher, 0, x) + randn({n, spec.outputs}, gen) * spec.noise;
  auto forward = [](const std::vector<at::Tensor>& p, const at::Tensor& in) {
    return mlpForward(p, 0, in);
  };
  return assemble(x, y, as_leaves(mlpWeights(widths, gen)), forward, spec.train_samples,
                  "tanh MLP " + std::to_string(spec.inputs) + "-" + std::to_string(spec.outputs));
}

SyntheticProblem makeConvMlpProblem(const ConvMlpSpec& spec) {
  at::NoGradGuard no_grad;
  auto gen = at::detail::createCPUGenerator(spec.seed);
  const int64_t n = spec.train_samples + spec.validation_samples;
  const int64_t side = spec.image_size - 2;  // 3x3 valid convolution
  auto x = randn({n, 1, spec.image_size, spec.image_size}, gen);
  auto make_params = [&]() {
    std::vector<at::Tensor> p{randn({spec.channels, 1, 3, 3}, gen) / 3.0,
                              randn({spec.channels}, gen) * 0.1};
    auto head = mlpWeights({spec.channels * side * side, spec.hidden, spec.outputs}, gen);
    p.insert(p.end(), head.begin(), head.end());
    return p;
  };
  auto forward = [](const std::vector<at::Tensor>& p, const at::Tensor& in) {
    auto h = at::tanh(at::conv2d(in, p[0], p[1])).flatten(1);
    return mlpForward(p, 2, h);
  };
  auto teacher = make_params();
  for (auto& w : teacher) w = w * 2.0;
  auto y = forward(teacher, x) + randn({n, spec.outputs}, gen) * spec.noise;
  return assemble(x, y, as_leaves(make_params()), forward, spec.train_samples, "conv+MLP");
}

at::Tensor ridgeSolution(const SyntheticProblem& ridge, int64_t excluded, int64_t n_norm) {
  auto x = ridge.inputs.index_select(0, indexTensor(ridge.train)).to(at::kDouble);
  auto y = ridge.targets.index_select(0, indexTensor(ridge.train)).to(at::kDouble);
  if (excluded >= 0) {
    auto keep = at::ones({x.size(0)}, at::kBool);
    keep[excluded] = false;
    x = x.index({keep});
    y = y.index({keep});
  }
  const double c = 2.0 / static_cast<double>(n_norm);
  auto a = c * x.t().mm(x) + ridge.problem.l2 * at::eye(x.size(1), at::kDouble);
  return at::linalg_solve(a, c * x.t().mm(y)).t();  // [1, features]
}

SyntheticProblem makeRidgeProblem(const RidgeSpec& spec) {
  at::NoGradGuard no_grad;
  auto gen = at::detail::createCPUGenerator(spec.seed);
  const int64_t n = spec.train_samples + spec.validation_samples;
  auto x = randn({n, spec.features}, gen);
  auto w_true = randn({1, spec.features}, gen);
  auto y = x.mm(w_true.t()) + randn({n, 1}, gen) * spec.noise;
  auto forward = [](const std::vector<at::Tensor>& p, const at::Tensor& in) {
    return in.mm(p[0].t());
  };
  auto s = assemble(x, y, as_leaves({at::zeros({1, spec.features})}), forward, spec.train_samples,
                    "ridge regression");
  s.problem.l2 = spec.l2;
  s.problem.params[0].copy_(ridgeSolution(s, -1, spec.train_samples).to(at::kFloat));
  return s;
}

double trainAdam(RegressionProblem& problem, const std::vector<int64_t>& train,
                 const AdamSpec& spec) {
  validateProblem(problem);
  if (train.empty() || spec.steps < 0 || spec.batch_size <= 0) {
    throw std::invalid_argument("train_adam: need training samples, steps >= 0, batch_size > 0");
  }
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;
  std::vector<at::Tensor> m, v;
  for (const auto& p : problem.params) {
    m.push_back(at::zeros_like(p).detach());
    v.push_back(at::zeros_like(p).detach());
  }
  std::mt19937_64 rng(spec.seed);
  auto order = train;
  size_t cursor = order.size();
  for (int64_t step = 1; step <= spec.steps; ++step) {
    std::vector<int64_t> batch;
    while (static_cast<int64_t>(batch.size()) < std::min<int64_t>(spec.batch_size, train.size())) {
      if (cursor == order.size()) {
        std::shuffle(order.begin(), order.end(), rng);
        cursor = 0;
      }
      batch.push_back(order[cursor++]);
    }
    auto loss = meanLoss(problem, indexTensor(batch));
    auto grads = torch::autograd::grad({loss}, problem.params, {}, false, false, true);
    at::NoGradGuard no_grad;
    const double c1 = 1.0 - std::pow(kBeta1, static_cast<double>(step));
    const double c2 = 1.0 - std::pow(kBeta2, static_cast<double>(step));
    for (size_t i = 0; i < grads.size(); ++i) {
      auto g = grads[i].defined() ? grads[i] : at::zeros_like(problem.params[i]);
      if (problem.l2 != 0.0) g = g + problem.l2 * problem.params[i];
      m[i].mul_(kBeta1).add_(g, 1.0 - kBeta1);
      v[i].mul_(kBeta2).addcmul_(g, g, 1.0 - kBeta2);
      problem.params[i].sub_(spec.learning_rate * (m[i] / c1) / ((v[i] / c2).sqrt() + kEps));
    }
  }
  at::NoGradGuard no_grad;
  return meanLoss(problem, indexTensor(train)).item<double>();
}

}  // namespace ftncfm::influence
