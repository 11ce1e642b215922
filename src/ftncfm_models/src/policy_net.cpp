#include "ftncfm_models/policy_net.h"

#include "ftncfm_core/image_resize.h"

#include <cstring>
#include <stdexcept>
#include <string>

namespace ftncfm::models {
namespace {

namespace F = torch::nn::functional;

// Side of the map after one stride-2 conv with "same" padding.
int64_t halved(int64_t size) { return (size + 1) / 2; }

torch::Tensor smallRandom(std::vector<int64_t> shape) { return torch::randn(shape) * 0.02; }

}  // namespace

Batch Batch::index(const torch::Tensor& rows) const {
  Batch sub;
  sub.images = images.index_select(0, rows);
  sub.tokens = tokens.index_select(0, rows);
  sub.padding_mask = padding_mask.index_select(0, rows);
  sub.state = state.index_select(0, rows);
  if (action.defined()) sub.action = action.index_select(0, rows);
  return sub;
}

BatchEncoder::BatchEncoder(ModelConfig config, Vocabulary vocabulary, Normalizer state,
                           Normalizer action)
    : config_(std::move(config)),
      vocabulary_(std::move(vocabulary)),
      state_(std::move(state)),
      action_(std::move(action)) {}

torch::Tensor BatchEncoder::imageTensor(const Image& image) const {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument("image of " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " has " +
                                std::to_string(image.rgb.size()) + " bytes, not width*height*3");
  }
  // The model owns its input transform: any other size goes through the project's one resize
  // (area averaging when shrinking), the function ingest made the training images with, so a
  // camera frame and its ingested copy give the same input.
  const bool same_size = image.width == config_.image_width && image.height == config_.image_height;
  const Image resized =
      same_size ? Image() : resizeImage(image, config_.image_width, config_.image_height);
  const Image& input = same_size ? image : resized;
  auto pixels = torch::from_blob(const_cast<uint8_t*>(input.rgb.data()),
                                 {input.height, input.width, 3}, torch::kUInt8)
                    .permute({2, 0, 1})
                    .to(torch::kFloat32)
                    .div_(255.0);
  return pixels;
}

Batch BatchEncoder::encodeObservations(const std::vector<const Observation*>& observations) const {
  const auto n = static_cast<int64_t>(observations.size());
  const int64_t tokens = config_.max_instruction_tokens;
  Batch batch;
  batch.images = torch::empty({n, 3, config_.image_height, config_.image_width});
  batch.tokens = torch::empty({n, tokens}, torch::kInt64);
  batch.state = torch::empty({n, static_cast<int64_t>(config_.state_dim)});
  const size_t plane = static_cast<size_t>(config_.image_width) * config_.image_height;
  auto* image_data = batch.images.data_ptr<float>();
  auto* token_data = batch.tokens.data_ptr<int64_t>();
  auto* state_data = batch.state.data_ptr<float>();
  for (int64_t i = 0; i < n; ++i) {
    const Observation& obs = *observations[i];
    const Image& image = obs.image;
    if (image.width == config_.image_width && image.height == config_.image_height &&
        image.rgb.size() == plane * 3) {
      // Fast path: HWC uint8 -> CHW float without a temporary tensor.
      float* out = image_data + i * 3 * plane;
      for (size_t p = 0; p < plane; ++p) {
        for (size_t c = 0; c < 3; ++c) out[c * plane + p] = image.rgb[p * 3 + c] / 255.0f;
      }
    } else {
      batch.images[i].copy_(imageTensor(image));
    }
    const auto ids = vocabulary_.encode(obs.instruction, config_.max_instruction_tokens);
    std::memcpy(token_data + i * tokens, ids.data(), ids.size() * sizeof(int64_t));
    if (obs.state.size() != static_cast<size_t>(config_.state_dim)) {
      throw std::invalid_argument("observation state has " + std::to_string(obs.state.size()) +
                                  " entries, the model expects " +
                                  std::to_string(config_.state_dim));
    }
    const auto state = state_.normalize(obs.state);
    std::memcpy(state_data + i * config_.state_dim, state.data(), state.size() * sizeof(float));
  }
  batch.padding_mask = batch.tokens.eq(Vocabulary::kPad);
  return batch;
}

Batch BatchEncoder::encode(const std::vector<const Observation*>& observations) const {
  return encodeObservations(observations);
}

Batch BatchEncoder::encode(const Dataset& data, const std::vector<size_t>& indices) const {
  std::vector<const Observation*> observations;
  observations.reserve(indices.size());
  for (size_t index : indices) {
    if (index >= data.samples.size()) {
      throw std::out_of_range("sample index " + std::to_string(index) + " >= data set size " +
                              std::to_string(data.samples.size()));
    }
    observations.push_back(&data.samples[index].obs);
  }
  Batch batch = encodeObservations(observations);
  const auto n = static_cast<int64_t>(indices.size());
  batch.action = torch::empty({n, static_cast<int64_t>(config_.action_dim)});
  auto* action_data = batch.action.data_ptr<float>();
  for (int64_t i = 0; i < n; ++i) {
    const auto& sample = data.samples[indices[i]];
    if (sample.action.size() != static_cast<size_t>(config_.action_dim)) {
      throw std::invalid_argument("sample " + sample.id.str() + " has an action of " +
                                  std::to_string(sample.action.size()) +
                                  " entries, the model expects " +
                                  std::to_string(config_.action_dim));
    }
    const auto action = action_.normalize(sample.action);
    std::memcpy(action_data + i * config_.action_dim, action.data(), action.size() * sizeof(float));
  }
  return batch;
}

std::vector<std::vector<float>> BatchEncoder::denormalizeActions(
    const torch::Tensor& normalized) const {
  const auto rows = normalized.detach().to(torch::kFloat32).contiguous();
  std::vector<std::vector<float>> actions(static_cast<size_t>(rows.size(0)));
  const float* data = rows.data_ptr<float>();
  const auto dim = static_cast<size_t>(rows.size(1));
  for (size_t i = 0; i < actions.size(); ++i) {
    actions[i] = action_.denormalize(std::vector<float>(data + i * dim, data + (i + 1) * dim));
  }
  return actions;
}

ImageEncoderImpl::ImageEncoderImpl(const ModelConfig& config)
    : type_(config.image_encoder), coordinate_channels_(config.coordinate_channels) {
  convs_ = register_module("convs", torch::nn::Sequential());
  if (type_ == "film_keypoints") film_ = register_module("film", torch::nn::ModuleList());
  int64_t channels = coordinate_channels_ ? 5 : 3;
  int64_t height = config.image_height, width = config.image_width;
  for (size_t i = 0; i < config.cnn_channels.size(); ++i) {
    constexpr int64_t kernel = 3;
    const int64_t stride = config.cnnStride(i);
    const int64_t out = config.cnn_channels[i];
    torch::nn::Conv2d conv(
        torch::nn::Conv2dOptions(channels, out, kernel).stride(stride).padding(kernel / 2));
    convs_->push_back(conv);
    convs_->push_back(torch::nn::ReLU());
    conv_layers_.push_back(conv);
    if (film_ && i > 0) {
      torch::nn::Linear film(config.d_model, 2 * out);
      // Start as the identity modulation (scale 1 + 0, shift 0): the CNN trains as a plain one
      // until the instruction has learned what to highlight.
      torch::NoGradGuard no_grad;
      film->weight.normal_(0.0, 0.02);
      film->bias.zero_();
      film_->push_back(film);
      film_layers_.push_back(film);
    }
    channels = out;
    if (stride == 2) {
      height = halved(height);
      width = halved(width);
    }
  }
  if (type_ == "cnn_patches") {
    token_count_ = height * width;
    project_ = register_module("project", torch::nn::Linear(channels, config.d_model));
  } else {
    token_count_ = config.keypoints;
    keypoint_maps_ =
        register_module("keypoint_maps",
                        torch::nn::Conv2d(torch::nn::Conv2dOptions(channels, config.keypoints, 1)));
    project_ = register_module("project", torch::nn::Linear(2, config.d_model));
  }
  position_ = register_parameter("position", smallRandom({token_count_, 1, config.d_model}));
}

torch::Tensor ImageEncoderImpl::forward(const torch::Tensor& images,
                                        const torch::Tensor& condition) {
  auto x = (images - 0.5) / 0.25;
  const int64_t n = x.size(0), height = x.size(2), width = x.size(3);
  if (coordinate_channels_) {
    const auto ys =
        torch::linspace(-1.0, 1.0, height).view({1, 1, height, 1}).expand({n, 1, height, width});
    const auto xs =
        torch::linspace(-1.0, 1.0, width).view({1, 1, 1, width}).expand({n, 1, height, width});
    x = torch::cat({x, xs, ys}, 1);
  }
  if (conditioned() && !condition.defined()) {
    throw std::invalid_argument("film_keypoints image encoder needs the instruction condition");
  }
  for (size_t i = 0; i < conv_layers_.size(); ++i) {
    x = conv_layers_[i]->forward(x);
    if (conditioned() && i > 0) {
      const auto modulation = film_layers_[i - 1]->forward(condition).unsqueeze(2).unsqueeze(3);
      const auto parts = modulation.chunk(2, 1);  // (N, C, 1, 1) each
      x = x * (parts[0] + 1.0) + parts[1];
    }
    x = torch::relu(x);
  }  // (N, C, h, w)
  if (type_ == "cnn_patches") {
    const auto tokens = x.flatten(2).permute({2, 0, 1});  // (h*w, N, C)
    return project_->forward(tokens) + position_;
  }
  // Spatial softmax: the expected image position of each keypoint map.
  const auto maps = keypoint_maps_->forward(x);
  const int64_t h = maps.size(2), w = maps.size(3);
  const auto attention = torch::softmax(maps.flatten(2), 2);  // (N, K, h*w)
  const auto grid_y = torch::linspace(-1.0, 1.0, h).view({h, 1}).expand({h, w}).reshape({h * w});
  const auto grid_x = torch::linspace(-1.0, 1.0, w).view({1, w}).expand({h, w}).reshape({h * w});
  const auto points = torch::stack({(attention * grid_x).sum(2), (attention * grid_y).sum(2)}, 2);
  return project_->forward(points.permute({1, 0, 2})) + position_;  // (K, N, d)
}

PolicyNetImpl::PolicyNetImpl(const ModelConfig& config) : config_(config) {
  config_.validate();
  image_ = register_module("image", ImageEncoder(config_));
  word_embedding_ = register_module(
      "word_embedding",
      torch::nn::Embedding(torch::nn::EmbeddingOptions(config_.vocabulary_size, config_.d_model)));
  word_position_ = register_parameter(
      "word_position", smallRandom({config_.max_instruction_tokens, 1, config_.d_model}));
  if (config_.state_dim > 0) {
    state_mlp_ = register_module(
        "state_mlp", torch::nn::Sequential(torch::nn::Linear(config_.state_dim, config_.d_model),
                                           torch::nn::ReLU(),
                                           torch::nn::Linear(config_.d_model, config_.d_model)));
  }
  cls_ = register_parameter("cls", smallRandom({1, 1, config_.d_model}));
  transformer_ = register_module(
      "transformer", torch::nn::TransformerEncoder(torch::nn::TransformerEncoderLayer(
                                                       torch::nn::TransformerEncoderLayerOptions(
                                                           config_.d_model, config_.heads)
                                                           .dim_feedforward(config_.feedforward)
                                                           .dropout(config_.dropout)),
                                                   config_.layers));
  head_ = register_module(
      "head", torch::nn::Sequential(torch::nn::Linear(config_.d_model, config_.action_hidden),
                                    torch::nn::ReLU(),
                                    torch::nn::Linear(config_.action_hidden, config_.action_dim)));
  // Registered last, so every other parameter is drawn exactly as without the option.
  if (config_.orderedFilmCondition()) {
    ordered_condition_ = register_module(
        "ordered_condition",
        torch::nn::Linear(config_.max_instruction_tokens * config_.d_model, config_.d_model));
  }
}

torch::Tensor PolicyNetImpl::instructionCondition(const torch::Tensor& words,
                                                  const torch::Tensor& padding_mask) {
  const auto real = padding_mask.logical_not().unsqueeze(2).to(words.dtype());
  if (!ordered_condition_) {
    // Mean embedding of the instruction's real words: what the image encoder should look for.
    return (words * real).sum(1) / real.sum(1).clamp_min(1.0);
  }
  // The word slots in order, padding zeroed, padded up to max_instruction_tokens.
  const int64_t missing = config_.max_instruction_tokens - words.size(1);
  auto slots = words * real;
  if (missing > 0) {
    slots = torch::nn::functional::pad(slots,
                                       torch::nn::functional::PadFuncOptions({0, 0, 0, missing}));
  }
  return ordered_condition_->forward(slots.flatten(1));
}

torch::Tensor PolicyNetImpl::embed(const torch::Tensor& images, const torch::Tensor& tokens,
                                   const torch::Tensor& padding_mask, const torch::Tensor& state) {
  const int64_t n = images.size(0);
  const auto words = word_embedding_->forward(tokens);  // (N, T, d)
  torch::Tensor condition;
  if (image_->conditioned()) condition = instructionCondition(words, padding_mask);
  const auto image_tokens = image_->forward(images, condition);  // (Li, N, d)
  const auto word_tokens = words.transpose(0, 1) + word_position_;
  std::vector<torch::Tensor> sequence = {cls_.expand({1, n, config_.d_model})};
  int64_t leading = 1;  // tokens before the words that are never padding
  if (state_mlp_) {
    sequence.push_back(state_mlp_->forward(state).unsqueeze(0));
    ++leading;
  }
  sequence.push_back(word_tokens);
  sequence.push_back(image_tokens);
  const auto mask = torch::cat({torch::zeros({n, leading}, torch::kBool), padding_mask,
                                torch::zeros({n, image_tokens.size(0)}, torch::kBool)},
                               1);
  return transformer_->forward(torch::cat(sequence, 0), {}, mask)[0];
}

}  // namespace ftncfm::models
