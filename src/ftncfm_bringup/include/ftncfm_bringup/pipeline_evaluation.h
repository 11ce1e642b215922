// Closed-loop evaluation of a policy checkpoint with the library evaluator (ftncfm_sim's
// evaluate(), TorchPolicy): the same rollouts as `ftncfm_evaluate --policy checkpoint:PATH`,
// resumable through a JSONL file. Kept apart so only this file sees the model headers.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ftncfm_core/progress.h"

namespace ftncfm::bringup {

struct CheckpointScore {
  double success_rate = 0;                  // mean over tasks
  std::map<std::string, double> families;   // family -> mean over its tasks
  std::map<std::string, double> tasks;
  double wall_s = 0;
};

// Episodes `episodes` per task from seed_base + i; [] tasks = every benchmark task. Resumes from
// (and appends to) results_jsonl. Throws what the evaluator throws (naming the checkpoint).
CheckpointScore evaluateCheckpoint(const std::string& name, const std::string& checkpoint,
                                   const std::vector<std::string>& tasks, int episodes,
                                   uint64_t seed_base, int max_steps,
                                   const std::string& results_jsonl);

}  // namespace ftncfm::bringup
