// Sizes and choices of the observation encoder Phi_obs and the action head (SPEC, Representation
// and models). Plain data: stored in every checkpoint, so a model can be rebuilt from its file.
#pragma once

#include <string>
#include <vector>

namespace ftncfm {

struct ModelConfig {
  // "cnn_patches": every cell of the CNN's last feature map is one Transformer token (with a
  // learned position embedding), so attention can pick the cell the instruction names.
  // "cnn_keypoints": a spatial softmax turns each of `keypoints` feature maps into an (x, y)
  // token, the classic visuomotor keypoint layer.
  std::string image_encoder = "cnn_patches";
  int image_width = 64;  // input size; other images are resized (bilinear, antialiased)
  int image_height = 64;
  // One stride-2 3x3 conv + ReLU each: 64x64 -> 4x4 = 16 image tokens by default.
  std::vector<int> cnn_channels = {16, 32, 32, 32};
  bool coordinate_channels = true;               // append x/y ramps to the RGB input (CoordConv)
  int keypoints = 16;                            // cnn_keypoints only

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
};

}  // namespace ftncfm
