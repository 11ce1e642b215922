// Small self-made regression problems for tests, validation and benchmarks: a tanh MLP, a
// conv+MLP net and ridge regression, each with seeded data from a random teacher plus noise.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_influence/regression_problem.h"

namespace ftncfm::influence {

// A problem plus the data and split it was built from. Training samples are 0 .. train-1, the
// validation samples follow them.
struct SyntheticProblem {
  RegressionProblem problem;
  at::Tensor inputs;   // [N, ...] float
  at::Tensor targets;  // [N, k] float
  std::vector<int64_t> train;
  std::vector<int64_t> validation;
  std::string description;
};

struct MlpSpec {
  int64_t train_samples = 96;
  int64_t validation_samples = 32;
  int64_t inputs = 4;
  std::vector<int64_t> hidden = {12, 12};  // tanh after each hidden layer
  int64_t outputs = 2;
  double noise = 0.1;
  uint64_t seed = 0;
};
// params = [W0, b0, W1, b1, ...], W_l [out, in]: f(x) = W_L tanh(... tanh(W_0 x + b_0) ...) + b_L.
SyntheticProblem makeMlpProblem(const MlpSpec& spec);

struct ConvMlpSpec {
  int64_t train_samples = 64;
  int64_t validation_samples = 24;
  int64_t image_size = 6;  // 1 x image_size x image_size inputs
  int64_t channels = 4;    // 3x3 conv, tanh, then an MLP with one tanh hidden layer
  int64_t hidden = 8;
  int64_t outputs = 2;
  double noise = 0.1;
  uint64_t seed = 0;
};
SyntheticProblem makeConvMlpProblem(const ConvMlpSpec& spec);

struct RidgeSpec {
  int64_t train_samples = 80;
  int64_t validation_samples = 40;
  int64_t features = 6;
  double l2 = 0.05;
  double noise = 0.5;
  uint64_t seed = 0;
};
// Linear model f(x) = w^T x (one output, no bias) at the exact minimizer of the ridge objective
// over the training samples, computed in double precision.
SyntheticProblem makeRidgeProblem(const RidgeSpec& spec);

// Minimizer of (1/n_norm) sum_{j in train, j != excluded} (w^T x_j - y_j)^2 + (l2/2) ||w||^2
// (excluded < 0: none), in double: the leave-one-out retraining of the ridge problem.
at::Tensor ridgeSolution(const SyntheticProblem& ridge, int64_t excluded, int64_t n_norm);

struct AdamSpec {
  int64_t steps = 200;
  int64_t batch_size = 32;
  double learning_rate = 1e-2;
  uint64_t seed = 0;
};
// Adam on the objective (mean loss + l2/2 ||theta||^2) over seeded minibatches of train; returns
// the final mean training loss. Brings a synthetic net near a minimum, like a guide model.
double trainAdam(RegressionProblem& problem, const std::vector<int64_t>& train,
                 const AdamSpec& spec);

}  // namespace ftncfm::influence
