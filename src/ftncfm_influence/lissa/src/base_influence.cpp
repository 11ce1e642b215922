#include "ftncfm_influence/base_influence.h"

#include <stdexcept>

#include "ftncfm_influence/elite_selection.h"
#include "torch_lite.h"

namespace ftncfm::influence {

LissaResult taskInverseHvp(const RegressionProblem& problem,
                           const std::vector<int64_t>& train_indices,
                           const std::vector<int64_t>& validation_indices,
                           const LissaParams& params) {
  auto g_val = meanLossGradient(problem, validation_indices);
  return lissaInverseHvp(problem, g_val, train_indices, params);
}

std::vector<TaskInfluence> computeBaseInfluence(const RegressionProblem& problem,
                                                const std::vector<int64_t>& train_indices,
                                                const std::vector<TaskSamples>& tasks,
                                                const BaseInfluenceParams& params) {
  std::vector<TaskInfluence> out;
  for (size_t t = 0; t < tasks.size(); ++t) {
    const auto& task = tasks[t];
    if (task.validation.empty()) {
      throw std::invalid_argument("compute_base_influence: task '" + task.task +
                                  "' has no validation samples");
    }
    TaskInfluence result;
    result.task = task.task;
    auto lissa = params.lissa;
    lissa.seed = params.lissa.seed + t;
    result.lissa = taskInverseHvp(problem, train_indices, task.validation, lissa);
    result.s_val = result.lissa.solution;
    result.scores = directionalDerivatives(problem, result.s_val, task.scored, params.scoring);
    if (!task.scored.empty()) {
      const std::vector<int64_t> one_task(task.scored.size(), 0);
      for (auto pos : selectElites(result.scores, one_task, params.elite_fraction)) {
        result.elites.push_back(task.scored[static_cast<size_t>(pos)]);
      }
    }
    out.push_back(std::move(result));
  }
  return out;
}

}  // namespace ftncfm::influence
