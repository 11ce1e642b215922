// The one thing the influence library needs from a model and its data: a differentiable
// regression problem over indexed samples. The lead wraps the policy network in it.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace ftncfm::influence {

// Per-sample loss L_i = (1/k) ||f_i - y_i||^2 (torch's MSE, mean over the k outputs); a batch loss
// is the mean of L_i over the batch. The training objective whose Hessian H is inverted is
//   R(theta) = mean_i L_i(theta) + (l2 / 2) ||theta||^2,
// so l2 (ridge, 0 for a network trained with decoupled weight decay) enters H as l2 * I.
// predict must treat samples independently (no BatchNorm in training mode, no dropout): scores
// then do not depend on which other samples share a batch.
struct RegressionProblem {
  std::vector<at::Tensor> params;  // theta: requires_grad leaves, one dtype
  std::function<at::Tensor(const at::Tensor& idx)> predict;  // int64 [B] -> [B, k], differentiable
  std::function<at::Tensor(const at::Tensor& idx)> target;   // int64 [B] -> [B, k], no grad
  int64_t size = 0;                                          // samples are 0 .. size-1
  double l2 = 0.0;
};

// Throws std::invalid_argument naming the field that is missing or wrong.
void validateProblem(const RegressionProblem& problem);
int64_t parameterCount(const RegressionProblem& problem);

// Parameter-space vectors are flat 1-D tensors in the order and dtype of problem.params.
at::Tensor flatten(const std::vector<at::Tensor>& tensors);
std::vector<at::Tensor> unflatten(const at::Tensor& flat, const std::vector<at::Tensor>& like);
at::Tensor flatParameters(const RegressionProblem& problem);  // detached copy of theta
void setFlatParameters(RegressionProblem& problem, const at::Tensor& flat);

at::Tensor indexTensor(const std::vector<int64_t>& indices);
std::vector<int64_t> allIndices(int64_t n);

// Mean data loss over idx (no l2 term), differentiable.
at::Tensor meanLoss(const RegressionProblem& problem, const at::Tensor& idx);
// Flat gradient of the mean data loss over indices (g_val, g_test), detached; summed in chunks so
// memory stays bounded for a large validation set.
at::Tensor meanLossGradient(const RegressionProblem& problem, const std::vector<int64_t>& indices,
                            int64_t chunk_size = 256);

}  // namespace ftncfm::influence
