// Stage 1 end to end: per task, s_val = H^-1 g_val by LiSSA, Score_base for the task's samples, and
// the task's elites. Positive Score_base = helpful (up-weighting the sample lowers validation
// loss).
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/lissa.h"
#include "ftncfm_influence/regression_problem.h"

namespace ftncfm::influence {

struct TaskSamples {
  std::string task;
  std::vector<int64_t> validation;  // held-out samples of this task: g_val is their mean gradient
  std::vector<int64_t> scored;      // samples of this task to score (training samples)
};

struct TaskInfluence {
  std::string task;
  at::Tensor s_val;             // flat (H + d s I)^-1 g_val
  LissaResult lissa;            // diagnostics: scale, damping, residuals
  std::vector<double> scores;   // Score_base, aligned with TaskSamples::scored
  std::vector<int64_t> elites;  // sample indices (not positions), best first
};

struct BaseInfluenceParams {
  LissaParams lissa;
  ScoringOptions scoring;
  double elite_fraction = 0.05;  // K: top 5 % per task, at least one
};

// s_val of one task (LiSSA on the Hessian of train_indices' objective, v = g_val).
LissaResult taskInverseHvp(const RegressionProblem& problem,
                           const std::vector<int64_t>& train_indices,
                           const std::vector<int64_t>& validation_indices,
                           const LissaParams& params);

// Each task's LiSSA seed is params.lissa.seed + task position, so tasks are independent draws.
std::vector<TaskInfluence> computeBaseInfluence(const RegressionProblem& problem,
                                                const std::vector<int64_t>& train_indices,
                                                const std::vector<TaskSamples>& tasks,
                                                const BaseInfluenceParams& params);

}  // namespace ftncfm::influence
