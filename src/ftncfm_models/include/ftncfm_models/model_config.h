// Sizes and choices of the observation encoder Phi_obs and the action head (docs/algorithm.md,
// Representation and models). Plain data: stored in every checkpoint, so a model can be rebuilt
// from its file.
#pragma once

#include <string>
#include <vector>

namespace ftncfm::models {

struct ModelConfig {
  // "cnn_patches": every cell of the CNN's last feature map is one Transformer token (with a
  // learned position embedding), so attention can pick the cell the instruction names.
  // "cnn_keypoints": a spatial softmax turns each of `keypoints` feature maps into an (x, y)
  // token, the classic visuomotor keypoint layer.
  // "film_keypoints": as cnn_keypoints, but every conv after the first is FiLM-modulated by the
  // instruction (per-channel scale and shift from the mean word embedding), so the keypoint maps
  // can fire on the object the instruction names instead of tracking every object.
  // Default film_keypoints: on the benchmark it reaches half the validation loss of cnn_patches
  // in the same steps and is the only one of the three that passes the closed-loop goal
  // (docs/results.md, lab log).
  std::string image_encoder = "film_keypoints";
  int image_width = 64;  // input size; other images are resized (bilinear, antialiased)
  int image_height = 64;
  // One 3x3 conv + ReLU each. Default strides 2, 2, 1 for the keypoint encoders (64x64 -> a 16x16
  // map for the spatial softmax), 2 everywhere for cnn_patches (64x64 -> 8x8 = 64 tokens).
  std::vector<int> cnn_channels = {16, 32, 32};
  // Stride of each conv (1 or 2); empty = the default above (the last conv of a keypoint encoder
  // keeps its resolution, every other conv halves it).
  std::vector<int> cnn_strides;
  bool coordinate_channels = true;  // append x/y ramps to the RGB input (CoordConv)
  int keypoints = 16;               // cnn_keypoints only
  // film_keypoints: what the FiLM layers are conditioned on. "mean": the mean embedding of the
  // instruction's words (order-blind: "cylinder on the plate" = "plate on the cylinder").
  // "ordered": one Linear over the embeddings of the max_instruction_tokens word slots in order
  // (padding zeroed), so the condition can tell the object to pick from the place to put it
  // (docs/results.md, lever 2).
  std::string film_condition = "mean";

  int d_model = 64;  // token width, and the size of e
  int heads = 4;
  int layers = 2;
  int feedforward = 128;
  double dropout = 0.0;             // 0 keeps training independent of torch's global RNG
  int max_instruction_tokens = 16;  // longer instructions are truncated

  int action_hidden = 128;  // width of the action head's hidden layer

  // Set from the data the model is made for.
  int state_dim = 0;  // 0: no state token
  int action_dim = 0;
  int vocabulary_size = 0;

  // Throws std::invalid_argument naming the bad field.
  void validate() const;
  bool orderedFilmCondition() const {
    return image_encoder == "film_keypoints" && film_condition == "ordered";
  }
  int cnnStride(size_t layer) const;  // cnn_strides[layer], or the default rule above
};

}  // namespace ftncfm::models
