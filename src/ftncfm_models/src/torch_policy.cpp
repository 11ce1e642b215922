#include "ftncfm_models/torch_policy.h"

#include <filesystem>

namespace ftncfm::models {

TorchPolicy::TorchPolicy(const std::string& checkpoint_path, int threads)
    : model_(PolicyModel::load(checkpoint_path)),
      name_("torch_policy:" + std::filesystem::path(checkpoint_path).filename().string()) {
  if (threads > 0) setTorchThreads(threads);
}

TorchPolicy::TorchPolicy(PolicyModel model, std::string name)
    : model_(std::move(model)), name_(std::move(name)) {}

std::vector<float> TorchPolicy::act(const Observation& obs) { return model_.act(obs); }

}  // namespace ftncfm::models
