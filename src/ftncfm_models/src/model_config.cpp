#include "ftncfm_models/model_config.h"

#include <stdexcept>

namespace ftncfm::models {
namespace {

void requirePositive(int value, const char* field) {
  if (value <= 0) {
    throw std::invalid_argument(std::string("ModelConfig.") + field + " must be positive, got " +
                                std::to_string(value));
  }
}

}  // namespace

void ModelConfig::validate() const {
  if (image_encoder != "cnn_patches" && image_encoder != "cnn_keypoints" &&
      image_encoder != "film_keypoints") {
    throw std::invalid_argument("ModelConfig.image_encoder '" + image_encoder +
                                "' is not one of cnn_patches, cnn_keypoints, film_keypoints");
  }
  requirePositive(image_width, "image_width");
  requirePositive(image_height, "image_height");
  if (cnn_channels.empty()) throw std::invalid_argument("ModelConfig.cnn_channels is empty");
  for (int c : cnn_channels) requirePositive(c, "cnn_channels[]");
  if (!cnn_strides.empty() && cnn_strides.size() != cnn_channels.size()) {
    throw std::invalid_argument("ModelConfig.cnn_strides has " +
                                std::to_string(cnn_strides.size()) + " entries, cnn_channels " +
                                std::to_string(cnn_channels.size()));
  }
  for (int s : cnn_strides) {
    if (s != 1 && s != 2) throw std::invalid_argument("ModelConfig.cnn_strides[] must be 1 or 2");
  }
  if (image_encoder != "cnn_patches") requirePositive(keypoints, "keypoints");
  if (film_condition != "mean" && film_condition != "ordered") {
    throw std::invalid_argument("ModelConfig.film_condition '" + film_condition +
                                "' is not one of mean, ordered");
  }
  requirePositive(d_model, "d_model");
  requirePositive(heads, "heads");
  if (d_model % heads != 0) {
    throw std::invalid_argument("ModelConfig.d_model (" + std::to_string(d_model) +
                                ") must be divisible by heads (" + std::to_string(heads) + ")");
  }
  requirePositive(layers, "layers");
  requirePositive(feedforward, "feedforward");
  if (!(dropout >= 0.0 && dropout < 1.0)) {  // NaN too
    throw std::invalid_argument("ModelConfig.dropout must be in [0, 1)");
  }
  requirePositive(max_instruction_tokens, "max_instruction_tokens");
  requirePositive(action_hidden, "action_hidden");
  if (state_dim < 0) throw std::invalid_argument("ModelConfig.state_dim must not be negative");
  requirePositive(action_dim, "action_dim");
  if (vocabulary_size < 2) throw std::invalid_argument("ModelConfig.vocabulary_size must be >= 2");
}

int ModelConfig::cnnStride(size_t layer) const {
  if (!cnn_strides.empty()) return cnn_strides.at(layer);
  const bool last = layer + 1 == cnn_channels.size();
  return image_encoder != "cnn_patches" && last ? 1 : 2;
}

}  // namespace ftncfm::models
