// The named options of a training run, shared by ftncfm_train's flags (--max-steps 500) and
// train_node's parameters (max_steps: 500), so both accept the same settings with one meaning.
// Paths (data set, checkpoint, training state) are not options: each front end takes them itself.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_models/training.h"

namespace ftncfm::models {

struct TrainingRunOptions {
  TrainingConfig config;
  // Guide model (docs/algorithm.md): guide_of > 0 trains exactly guideBudgetSteps(guide_of,
  // guide_fraction) steps, guide_of being the standard (full-data) budget's step count.
  int64_t guide_of = 0;
  double guide_fraction = 0.10;

  // config with the guide budget applied, validated; throws std::invalid_argument.
  TrainingConfig resolved() const;
};

// Every option name, spelled with '_' (ftncfm_train writes them as --name with '-' for '_').
const std::vector<std::string>& trainingOptionNames();

// Sets option `name` from its text ("16,32,32" for lists, true/false for switches); throws
// std::invalid_argument naming the option for an unknown name or a bad value.
void setTrainingOption(TrainingRunOptions& options, const std::string& name,
                       const std::string& value);

}  // namespace ftncfm::models
