// The default FeatureNetwork of stage 3: h = [e ; normalized A] from a frozen guide policy
// (ftncfm::models::PolicyModel), e = Phi_obs(V, L, S) by the policy's own encoder
// (PolicyNet::embed) and A standardized by the checkpoint's action normalizer, as the feature job
// computes h. Only the .cpp includes <torch/torch.h>; this header needs ATen's Tensor type alone.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_distill/feature_network.h"

namespace ftncfm {
namespace models {
class PolicyModel;
}
namespace distill {

class GuideFeatures : public FeatureNetwork {
 public:
  // Takes the model over, puts it in evaluation mode on `device` and sets requires_grad(false) on
  // every parameter (the network stays frozen even without the distiller). instructions[t] is the
  // instruction text of the task with task_index t: features(..., t) encodes it for every row.
  GuideFeatures(models::PolicyModel model, std::vector<std::string> instructions,
                const std::string& device = "cpu");
  ~GuideFeatures() override;
  GuideFeatures(const GuideFeatures&) = delete;
  GuideFeatures& operator=(const GuideFeatures&) = delete;

  int64_t featureDim() const override;  // d_model + action_dim
  // images [B, 3, H, W] float in [0, 1] at the model's input size, states [B, S] and actions
  // [B, A] in raw units. Throws std::invalid_argument on a bad shape or an unknown task.
  at::Tensor features(const at::Tensor& images, const at::Tensor& states, const at::Tensor& actions,
                      int64_t task) override;
  // The same with one instruction per row, encoded in place of the task's (real samples keep their
  // own phrasing, so their h is the feature job's h; a synthetic sample its init's). Throws
  // std::invalid_argument unless there is one per row.
  at::Tensor featuresWithInstructions(const at::Tensor& images, const at::Tensor& states,
                                      const at::Tensor& actions, int64_t task,
                                      const std::vector<std::string>& instructions) override;
  std::vector<at::Tensor> parameters() const override;

  const models::PolicyModel& model() const;
  const std::vector<std::string>& instructions() const;
  int imageWidth() const;
  int imageHeight() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace distill
}  // namespace ftncfm
