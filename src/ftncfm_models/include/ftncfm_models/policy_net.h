// The LibTorch networks behind PolicyModel. Include this only in translation units that work on
// tensors (training, influence, distillation): it pulls in <torch/torch.h>.
//
// Conventions: images are float (N, 3, H, W) in [0, 1] (the network normalizes them), tokens are
// int64 (N, T) word ids with a bool padding mask (N, T) (true = padding), states and actions are
// normalized (see Normalizer). Everything is differentiable in the inputs, so synthetic images,
// states and actions can be optimized through features().
#pragma once

#include <torch/torch.h>

#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_models/model_config.h"
#include "ftncfm_models/normalizer.h"
#include "ftncfm_models/vocabulary.h"

namespace ftncfm::models {

struct Batch {
  torch::Tensor images;        // float (N, 3, H, W) in [0, 1]
  torch::Tensor tokens;        // int64 (N, T)
  torch::Tensor padding_mask;  // bool (N, T), true where tokens == Vocabulary::kPad
  torch::Tensor state;         // float (N, S), normalized
  torch::Tensor action;        // float (N, A), normalized; undefined for observation batches
  int64_t size() const { return images.size(0); }
  Batch index(const torch::Tensor& rows) const;  // a sub-batch (index_select on every field)
};

// Turns samples and observations into network inputs.
class BatchEncoder {
 public:
  BatchEncoder(ModelConfig config, Vocabulary vocabulary, Normalizer state, Normalizer action);
  Batch encode(const Dataset& data, const std::vector<size_t>& indices) const;
  Batch encode(const std::vector<const Observation*>& observations) const;
  // uint8 RGB -> float (3, H, W) in [0, 1] at the model's input size.
  torch::Tensor imageTensor(const Image& image) const;
  // Normalized network output -> action space.
  std::vector<std::vector<float>> denormalizeActions(const torch::Tensor& normalized) const;

  const ModelConfig& config() const { return config_; }
  const Vocabulary& vocabulary() const { return vocabulary_; }
  const Normalizer& stateNormalizer() const { return state_; }
  const Normalizer& actionNormalizer() const { return action_; }

 private:
  Batch encodeObservations(const std::vector<const Observation*>& observations) const;
  ModelConfig config_;
  Vocabulary vocabulary_;
  Normalizer state_;
  Normalizer action_;
};

// Image -> tokens (L, N, d_model) and their position embeddings already added.
class ImageEncoderImpl : public torch::nn::Module {
 public:
  explicit ImageEncoderImpl(const ModelConfig& config);
  // condition: (N, d_model) instruction summary; used by film_keypoints only (may be undefined
  // for the other encoders).
  torch::Tensor forward(const torch::Tensor& images, const torch::Tensor& condition = {});
  int64_t tokenCount() const { return token_count_; }
  bool conditioned() const { return !film_layers_.empty(); }

 private:
  std::string type_;
  bool coordinate_channels_;
  torch::nn::Sequential convs_{nullptr};        // conv, ReLU, conv, ReLU, ... (the parameter names)
  std::vector<torch::nn::Conv2d> conv_layers_;  // the convs of convs_, applied one by one
  torch::nn::ModuleList film_{nullptr};         // film_keypoints: per conv after the first, d -> 2C
  std::vector<torch::nn::Linear> film_layers_;
  torch::nn::Conv2d keypoint_maps_{nullptr};  // keypoint encoders only
  torch::nn::Linear project_{nullptr};
  torch::Tensor position_;  // (L, 1, d_model): per cell (patches) or per keypoint identity
  int64_t token_count_ = 0;
};
TORCH_MODULE(ImageEncoder);

// Phi_obs(V, L, S) -> e, followed by the action head. The action never enters the encoder.
class PolicyNetImpl : public torch::nn::Module {
 public:
  explicit PolicyNetImpl(const ModelConfig& config);
  // e: (N, d_model).
  torch::Tensor embed(const torch::Tensor& images, const torch::Tensor& tokens,
                      const torch::Tensor& padding_mask, const torch::Tensor& state);
  torch::Tensor embed(const Batch& batch) {
    return embed(batch.images, batch.tokens, batch.padding_mask, batch.state);
  }
  // Normalized action: (N, action_dim).
  torch::Tensor forward(const Batch& batch) { return head_->forward(embed(batch)); }
  torch::Tensor actionFromEmbedding(const torch::Tensor& e) { return head_->forward(e); }
  // h = [e ; normalized action]: (N, d_model + action_dim).
  torch::Tensor features(const Batch& batch) { return torch::cat({embed(batch), batch.action}, 1); }
  // MSE on normalized actions, mean over samples and action dimensions.
  torch::Tensor loss(const Batch& batch) { return torch::mse_loss(forward(batch), batch.action); }
  // sum_i w_i l_i / sum_i w_i, l_i the sample's MSE over action dimensions; `weights` (N) float.
  // Importance weights 1 / (n p) make a p-drawn coreset's loss an estimate of the real one.
  torch::Tensor loss(const Batch& batch, const torch::Tensor& weights) {
    const auto per_sample =
        torch::mse_loss(forward(batch), batch.action, at::Reduction::None).mean(1);
    return (per_sample * weights).sum() / weights.sum();
  }
  const ModelConfig& config() const { return config_; }
  // The FiLM condition of film_keypoints (ModelConfig::film_condition) from the word embeddings
  // (N, T, d) and the padding mask (N, T): (N, d).
  torch::Tensor instructionCondition(const torch::Tensor& words, const torch::Tensor& padding_mask);

 private:
  ModelConfig config_;
  ImageEncoder image_{nullptr};
  torch::nn::Embedding word_embedding_{nullptr};
  torch::Tensor word_position_;  // (T, 1, d_model)
  torch::nn::Sequential state_mlp_{nullptr};
  torch::Tensor cls_;  // (1, 1, d_model), the pooled token that becomes e
  torch::nn::TransformerEncoder transformer_{nullptr};
  torch::nn::Sequential head_{nullptr};
  torch::nn::Linear ordered_condition_{nullptr};  // film_condition "ordered" only
};
TORCH_MODULE(PolicyNet);

}  // namespace ftncfm::models
