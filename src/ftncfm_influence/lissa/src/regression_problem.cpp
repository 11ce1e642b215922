#include "ftncfm_influence/regression_problem.h"

#include <stdexcept>
#include <string>

#include "torch_lite.h"

namespace ftncfm::influence {

void validateProblem(const RegressionProblem& problem) {
  if (problem.params.empty()) {
    throw std::invalid_argument("RegressionProblem.params is empty");
  }
  for (size_t i = 0; i < problem.params.size(); ++i) {
    const auto& p = problem.params[i];
    if (!p.defined() || !p.requires_grad()) {
      throw std::invalid_argument("RegressionProblem.params[" + std::to_string(i) +
                                  "] is undefined or does not require grad");
    }
    if (p.scalar_type() != problem.params[0].scalar_type()) {
      throw std::invalid_argument("RegressionProblem.params[" + std::to_string(i) +
                                  "] has a different dtype from params[0]");
    }
  }
  if (!problem.predict) throw std::invalid_argument("RegressionProblem.predict is not set");
  if (!problem.target) throw std::invalid_argument("RegressionProblem.target is not set");
  if (problem.size <= 0) throw std::invalid_argument("RegressionProblem.size must be positive");
  if (!(problem.l2 >= 0.0)) throw std::invalid_argument("RegressionProblem.l2 must be >= 0");
}

int64_t parameterCount(const RegressionProblem& problem) {
  int64_t n = 0;
  for (const auto& p : problem.params) n += p.numel();
  return n;
}

at::Tensor flatten(const std::vector<at::Tensor>& tensors) {
  std::vector<at::Tensor> flat;
  flat.reserve(tensors.size());
  for (const auto& t : tensors) flat.push_back(t.reshape({-1}));
  return at::cat(flat);
}

std::vector<at::Tensor> unflatten(const at::Tensor& flat, const std::vector<at::Tensor>& like) {
  std::vector<at::Tensor> out;
  out.reserve(like.size());
  int64_t offset = 0;
  for (const auto& t : like) {
    out.push_back(flat.narrow(0, offset, t.numel()).view(t.sizes()));
    offset += t.numel();
  }
  if (offset != flat.numel()) {
    throw std::invalid_argument("unflatten: flat vector has " + std::to_string(flat.numel()) +
                                " entries, the parameters " + std::to_string(offset));
  }
  return out;
}

at::Tensor flatParameters(const RegressionProblem& problem) {
  at::NoGradGuard no_grad;
  return flatten(problem.params).clone();
}

void setFlatParameters(RegressionProblem& problem, const at::Tensor& flat) {
  at::NoGradGuard no_grad;
  auto parts = unflatten(flat, problem.params);
  for (size_t i = 0; i < parts.size(); ++i) problem.params[i].copy_(parts[i]);
}

at::Tensor indexTensor(const std::vector<int64_t>& indices) {
  return at::tensor(indices, at::kLong);
}

std::vector<int64_t> allIndices(int64_t n) {
  std::vector<int64_t> idx(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) idx[static_cast<size_t>(i)] = i;
  return idx;
}

at::Tensor meanLoss(const RegressionProblem& problem, const at::Tensor& idx) {
  auto outputs = problem.predict(idx);
  auto targets = problem.target(idx);
  if (outputs.sizes() != targets.sizes()) {
    throw std::invalid_argument("RegressionProblem: predict and target shapes differ");
  }
  return at::mse_loss(outputs, targets.to(outputs.scalar_type()));
}

at::Tensor meanLossGradient(const RegressionProblem& problem, const std::vector<int64_t>& indices,
                            int64_t chunk_size) {
  if (indices.empty()) throw std::invalid_argument("mean_loss_gradient: no indices");
  if (chunk_size <= 0) throw std::invalid_argument("mean_loss_gradient: chunk_size must be > 0");
  const auto n = static_cast<int64_t>(indices.size());
  at::Tensor total;
  for (int64_t begin = 0; begin < n; begin += chunk_size) {
    const int64_t end = std::min(n, begin + chunk_size);
    std::vector<int64_t> chunk(indices.begin() + begin, indices.begin() + end);
    auto loss = meanLoss(problem, indexTensor(chunk)) * (static_cast<double>(end - begin) / n);
    auto grads = torch::autograd::grad({loss}, problem.params, {}, false, false, true);
    for (size_t i = 0; i < grads.size(); ++i) {
      if (!grads[i].defined()) grads[i] = at::zeros_like(problem.params[i]);
    }
    auto flat = flatten(grads).detach();
    total = total.defined() ? total + flat : flat;
  }
  return total;
}

}  // namespace ftncfm::influence
