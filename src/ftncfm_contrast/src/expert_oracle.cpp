#include "ftncfm_contrast/expert_oracle.h"

#include <cmath>
#include <stdexcept>

#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace contrast {

ActionDifference actionDifference(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != static_cast<size_t>(sim::kActionSize) ||
      b.size() != static_cast<size_t>(sim::kActionSize))
    throw std::invalid_argument("actionDifference: actions must have " +
                                std::to_string(sim::kActionSize) + " values, got " +
                                std::to_string(a.size()) + " and " + std::to_string(b.size()));
  ActionDifference d;
  d.velocity =
      std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) + std::pow(a[2] - b[2], 2));
  d.gripper = std::abs(a[3] - b[3]);
  return d;
}

std::vector<float> expertAction(const sim::SimEnv& env, const ExpertPhase& phase) {
  sim::ExpertPolicy expert(&env);
  expert.reset(env.spec().instruction);
  expert.resumeAt(phase.phase, phase.steps);
  return expert.act(Observation());  // the expert reads privileged state, not the observation
}

PhaseInference inferExpertPhases(const sim::SimEnv& env, const std::vector<float>& recorded_action,
                                 double velocity_tolerance, double gripper_tolerance) {
  PhaseInference result;
  bool first = true;
  const std::string& family = sim::findTask(env.spec().task).family;
  for (const auto& phase : sim::ExpertPolicy::phases(family)) {
    for (int steps = 0; steps <= kMaxPhaseSteps; ++steps) {
      const ExpertPhase candidate{phase, steps};
      const ActionDifference d = actionDifference(expertAction(env, candidate), recorded_action);
      if (d.velocity <= velocity_tolerance && d.gripper <= gripper_tolerance)
        result.consistent.push_back(candidate);
      const bool closer =
          d.velocity < result.difference.velocity ||
          (d.velocity == result.difference.velocity && d.gripper < result.difference.gripper);
      if (first || closer) {
        result.closest = candidate;
        result.difference = d;
        first = false;
      }
    }
  }
  return result;
}

std::string toString(const ExpertPhase& phase) {
  return phase.steps == 0 ? phase.phase : phase.phase + "+" + std::to_string(phase.steps);
}

}  // namespace contrast
}  // namespace ftncfm
