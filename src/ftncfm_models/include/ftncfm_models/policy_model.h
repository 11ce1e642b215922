// A trained (or freshly initialized) policy with everything needed to use it alone: the network
// Phi_obs + action head, its ModelConfig, the vocabulary, the state/action normalization and the
// action space (docs/algorithm.md, Representation and models). Torch-free interface; the network
// itself is reachable through net() for code that includes ftncfm_core/policy_net.h.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/sample.h"
#include "ftncfm_models/model_config.h"
#include "ftncfm_models/normalizer.h"
#include "ftncfm_models/vocabulary.h"

namespace ftncfm::models {

class PolicyNetImpl;
class BatchEncoder;

constexpr uint32_t kPolicyCheckpointVersion = 1;

// torch::set_num_threads for callers that do not include torch (process-wide).
void setTorchThreads(int threads);

// The action space and data context a model was made for.
struct ModelMetadata {
  std::vector<std::string> state_names;
  std::vector<std::string> action_names;
  double control_rate_hz = 0.0;
};

class PolicyModel {
 public:
  // A new network with weights drawn from `seed`, for data described by the other arguments.
  // config.state_dim / action_dim are taken from the normalizers.
  PolicyModel(ModelConfig config, Vocabulary vocabulary, Normalizer state_normalizer,
              Normalizer action_normalizer, ModelMetadata metadata, uint64_t seed);
  // Vocabulary from the instructions and normalization from the states and actions of
  // data.samples[indices] (the training samples), metadata from `data`.
  static PolicyModel forData(const ModelConfig& config, const Dataset& data,
                             const std::vector<size_t>& indices, uint64_t seed);

  PolicyModel(PolicyModel&&) noexcept;
  PolicyModel& operator=(PolicyModel&&) noexcept;
  ~PolicyModel();
  PolicyModel clone() const;  // deep copy of the weights

  // Self-contained checkpoint, written atomically. load() throws std::runtime_error naming the
  // file and the problem (missing, not a checkpoint, wrong version, truncated, corrupt).
  void save(const std::string& path) const;
  static PolicyModel load(const std::string& path);

  // De-normalized actions; images of another size are resized to the model's input.
  std::vector<std::vector<float>> predict(const std::vector<Observation>& observations) const;
  std::vector<float> act(const Observation& observation) const;
  // e = Phi_obs(V, L, S) and h = [e ; normalized A] for data.samples[indices] (rows).
  std::vector<std::vector<float>> embeddings(const Dataset& data,
                                             const std::vector<size_t>& indices) const;
  std::vector<std::vector<float>> features(const Dataset& data,
                                           const std::vector<size_t>& indices) const;
  // Mean squared error on normalized actions over data.samples[indices] (0 when empty).
  double loss(const Dataset& data, const std::vector<size_t>& indices) const;

  size_t parameterCount() const;
  std::vector<float> flatParameters() const;  // all parameters in registration order

  const ModelConfig& config() const;
  const Vocabulary& vocabulary() const;
  const Normalizer& stateNormalizer() const;
  const Normalizer& actionNormalizer() const;
  const ModelMetadata& metadata() const;

  // Torch access (see ftncfm_core/policy_net.h).
  PolicyNetImpl& net();
  const PolicyNetImpl& net() const;
  const BatchEncoder& encoder() const;

 private:
  struct Impl;
  explicit PolicyModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftncfm::models
