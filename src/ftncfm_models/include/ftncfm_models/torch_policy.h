// A Policy backed by a PolicyModel checkpoint: what closed-loop evaluation runs for a trained
// policy. act() resizes the image to the model's input, tokenizes the instruction, normalizes
// the state and returns the de-normalized action.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_core/policy.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::models {

class TorchPolicy : public Policy {
 public:
  // threads > 0 sets torch's intra-op thread count (process-wide); 0 leaves it as it is.
  explicit TorchPolicy(const std::string& checkpoint_path, int threads = 1);
  explicit TorchPolicy(PolicyModel model, std::string name = "torch_policy");

  std::vector<float> act(const Observation& obs) override;
  std::string name() const override { return name_; }
  const PolicyModel& model() const { return model_; }

 private:
  PolicyModel model_;
  std::string name_;
};

}  // namespace ftncfm::models
