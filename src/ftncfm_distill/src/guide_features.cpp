#include "ftncfm_distill/guide_features.h"

#include <cstring>
#include <stdexcept>
#include <utility>

#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/policy_net.h"

namespace ftncfm {
namespace distill {

struct GuideFeatures::Impl {
  models::PolicyModel model;
  std::vector<std::string> instructions;
  torch::Device device;
  std::vector<torch::Tensor> task_tokens;  // [1, T] per task
  torch::Tensor state_mean, state_std, action_mean, action_std;

  Impl(models::PolicyModel m, std::vector<std::string> texts, const std::string& device_name)
      : model(std::move(m)), instructions(std::move(texts)), device(device_name) {}

  torch::Tensor tokens(const std::vector<std::string>& texts) const {
    const int64_t length = model.config().max_instruction_tokens;
    auto out = torch::empty({static_cast<int64_t>(texts.size()), length}, torch::kInt64);
    auto* data = out.data_ptr<int64_t>();
    for (size_t i = 0; i < texts.size(); ++i) {
      const auto ids = model.vocabulary().encode(texts[i], static_cast<int>(length));
      std::memcpy(data + static_cast<int64_t>(i) * length, ids.data(),
                  ids.size() * sizeof(int64_t));
    }
    return out.to(device);
  }

  void check(const torch::Tensor& images, const torch::Tensor& states,
             const torch::Tensor& actions) const {
    const auto& config = model.config();
    if (images.dim() != 4 || images.size(1) != 3 || images.size(2) != config.image_height ||
        images.size(3) != config.image_width) {
      throw std::invalid_argument(
          "guide features: images must be [B, 3, " + std::to_string(config.image_height) + ", " +
          std::to_string(config.image_width) + "], got " + c10::str(images.sizes()));
    }
    const int64_t rows = images.size(0);
    if (states.dim() != 2 || states.size(0) != rows || states.size(1) != config.state_dim) {
      throw std::invalid_argument("guide features: states must be [" + std::to_string(rows) + ", " +
                                  std::to_string(config.state_dim) + "], got " +
                                  c10::str(states.sizes()));
    }
    if (actions.dim() != 2 || actions.size(0) != rows || actions.size(1) != config.action_dim) {
      throw std::invalid_argument("guide features: actions must be [" + std::to_string(rows) +
                                  ", " + std::to_string(config.action_dim) + "], got " +
                                  c10::str(actions.sizes()));
    }
  }

  torch::Tensor compute(const torch::Tensor& images, const torch::Tensor& states,
                        const torch::Tensor& actions, const torch::Tensor& tokens) {
    check(images, states, actions);
    // The model's own transforms: states and actions standardized exactly as Normalizer does
    // ((x - mean) / std in float), images as given (float in [0, 1], the network normalizes them).
    const torch::Tensor state = (states.to(torch::kFloat) - state_mean) / state_std;
    const torch::Tensor action = (actions.to(torch::kFloat) - action_mean) / action_std;
    const torch::Tensor padding = tokens.eq(models::Vocabulary::kPad);
    const torch::Tensor e = model.net().embed(images.to(torch::kFloat), tokens, padding, state);
    return torch::cat({e, action}, 1);
  }
};

namespace {

torch::Tensor vectorTensor(const std::vector<float>& values, const torch::Device& device) {
  return torch::tensor(values, torch::kFloat)
      .reshape({static_cast<int64_t>(values.size())})
      .to(device);
}

}  // namespace

GuideFeatures::GuideFeatures(models::PolicyModel model, std::vector<std::string> instructions,
                             const std::string& device)
    : impl_(std::make_unique<Impl>(std::move(model), std::move(instructions), device)) {
  auto& net = impl_->model.net();
  net.to(impl_->device);
  net.eval();
  for (auto& parameter : net.parameters()) parameter.requires_grad_(false);
  for (const auto& text : impl_->instructions) impl_->task_tokens.push_back(impl_->tokens({text}));
  impl_->state_mean = vectorTensor(impl_->model.stateNormalizer().mean, impl_->device);
  impl_->state_std = vectorTensor(impl_->model.stateNormalizer().std, impl_->device);
  impl_->action_mean = vectorTensor(impl_->model.actionNormalizer().mean, impl_->device);
  impl_->action_std = vectorTensor(impl_->model.actionNormalizer().std, impl_->device);
}

GuideFeatures::~GuideFeatures() = default;

int64_t GuideFeatures::featureDim() const {
  return impl_->model.config().d_model + impl_->model.config().action_dim;
}

at::Tensor GuideFeatures::features(const at::Tensor& images, const at::Tensor& states,
                                   const at::Tensor& actions, int64_t task) {
  if (task < 0 || task >= static_cast<int64_t>(impl_->task_tokens.size())) {
    throw std::invalid_argument("guide features: task index " + std::to_string(task) +
                                " has no instruction (" +
                                std::to_string(impl_->task_tokens.size()) + " tasks)");
  }
  const torch::Tensor tokens =
      impl_->task_tokens[static_cast<size_t>(task)].expand({images.size(0), -1});
  return impl_->compute(images, states, actions, tokens);
}

at::Tensor GuideFeatures::featuresWithInstructions(const at::Tensor& images,
                                                   const at::Tensor& states,
                                                   const at::Tensor& actions, int64_t /*task*/,
                                                   const std::vector<std::string>& instructions) {
  if (images.dim() < 1 || static_cast<int64_t>(instructions.size()) != images.size(0)) {
    throw std::invalid_argument("guide features: " + std::to_string(instructions.size()) +
                                " instructions for " +
                                std::to_string(images.dim() < 1 ? 0 : images.size(0)) + " rows");
  }
  return impl_->compute(images, states, actions, impl_->tokens(instructions));
}

std::vector<at::Tensor> GuideFeatures::parameters() const {
  return impl_->model.net().parameters();
}

const models::PolicyModel& GuideFeatures::model() const { return impl_->model; }
const std::vector<std::string>& GuideFeatures::instructions() const { return impl_->instructions; }
int GuideFeatures::imageWidth() const { return impl_->model.config().image_width; }
int GuideFeatures::imageHeight() const { return impl_->model.config().image_height; }

}  // namespace distill
}  // namespace ftncfm
