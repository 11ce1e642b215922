// The guide model Stage 1 takes its influence gradients from (docs/algorithm.md: the policy
// architecture, trained for the guide budget, 10 % of the standard full-data budget), for the tools
// that measure influence on it (influence_validation, influence_bench). Torch-free interface.
#pragma once

#include <cstdint>
#include <string>

#include "ftncfm_core/dataset.h"
#include "ftncfm_models/model_config.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::models {

struct GuideTrainingSettings {
  ModelConfig model;           // ModelConfig defaults: the default policy architecture
  int64_t standard_steps = 0;  // the full-data budget in optimizer steps (> 0)
  double fraction = 0.10;      // docs/algorithm.md default guide budget
  // The full-data baseline's optimizer settings (docs/results.md: lr 5e-4, batch 64), so the
  // guide is `fraction` of the run whose step count defines the standard budget.
  double learning_rate = 5e-4;
  int batch_size = 64;
  uint64_t seed = 42;
  int threads = 1;
  int64_t steps() const;  // guideBudgetSteps(standard_steps, fraction)
};

// train_steps (the mean over seeds: the "standard training budget", docs/results.md) of a
// full_data.json; throws std::runtime_error naming the file and the field.
int64_t standardStepsFromBaseline(const std::string& full_data_json);

struct GuideModel {
  PolicyModel model;
  int64_t steps = 0;
  double training_seconds = 0.0;
  double final_val_loss = 0.0;  // on data's validation split (measured, not used to stop)
};

// Trains exactly settings.steps() AdamW steps on data's training split.
GuideModel trainGuideModel(const Dataset& data, const GuideTrainingSettings& settings);

}  // namespace ftncfm::models
