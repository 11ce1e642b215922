#include "ftncfm_bringup/pipeline_evaluation.h"

#include <memory>

#include "ftncfm_core/checksum.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/torch_policy.h"
#include "ftncfm_sim/evaluation.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm::bringup {

CheckpointScore evaluateCheckpoint(const std::string& name, const std::string& checkpoint,
                                   const std::vector<std::string>& tasks, int episodes,
                                   uint64_t seed_base, int max_steps,
                                   const std::string& results_jsonl) {
  // Loaded once; each episode gets its own copy (TorchPolicy owns its model), as ftncfm_evaluate.
  auto model = std::make_shared<models::PolicyModel>(models::PolicyModel::load(checkpoint));
  const sim::PolicyFactory factory = [model, name](const sim::SimEnv&,
                                                   uint64_t) -> std::unique_ptr<Policy> {
    return std::make_unique<models::TorchPolicy>(model->clone(), name);
  };
  sim::EvaluationOptions options;
  options.tasks = tasks;
  options.episodes_per_task = episodes;
  options.seed_base = seed_base;
  options.max_steps = max_steps;
  options.results_jsonl = results_jsonl;
  options.policy_id = "checkpoint:" + fileChecksum(checkpoint);
  const sim::EvaluationReport report = sim::evaluate(name, factory, options);

  CheckpointScore score;
  score.success_rate = report.mean_success_rate;
  score.wall_s = report.total_wall_s;
  std::map<std::string, int> family_tasks;
  for (const auto& [task, summary] : report.tasks) {
    score.tasks[task] = summary.success_rate;
    const std::string& family = sim::findTask(task).family;
    score.families[family] += summary.success_rate;
    ++family_tasks[family];
  }
  for (auto& [family, total] : score.families) total /= family_tasks[family];
  return score;
}

}  // namespace ftncfm::bringup
