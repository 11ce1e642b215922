// The scripted expert as the oracle of a recorded state. The expert is a phase machine and its
// phase is not part of the recorded state, so the phases (and step counts within a timed phase)
// whose action at the state reproduces the recorded action are found by trying each; an edited
// scene is then judged by the actions of those same phases.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_sim/sim_env.h"

namespace ftncfm {
namespace contrast {

struct ExpertPhase {
  std::string phase;  // ExpertPolicy::phases(family)
  int steps = 0;      // steps already spent in it (the timed phases close and release count them)
};

// How two actions [vx, vy, vz, gripper] differ: the velocity part (Euclidean, m/s) and the
// gripper command (absolute, in [-1, 1] units). Throws std::invalid_argument on a wrong size.
struct ActionDifference {
  double velocity = 0;
  double gripper = 0;
};
ActionDifference actionDifference(const std::vector<float>& a, const std::vector<float>& b);

// The expert's action at the environment's current state, starting in `phase`.
std::vector<float> expertAction(const sim::SimEnv& env, const ExpertPhase& phase);

struct PhaseInference {
  // Every (phase, steps) whose action is within the tolerances of the recorded action; empty
  // when the expert does not reproduce it at this state.
  std::vector<ExpertPhase> consistent;
  ExpertPhase closest;          // the one nearest the recorded action (by velocity, then gripper)
  ActionDifference difference;  // of `closest`
};

// Tries every phase of the task's family with 0..kMaxPhaseSteps steps spent.
constexpr int kMaxPhaseSteps = 8;
PhaseInference inferExpertPhases(const sim::SimEnv& env, const std::vector<float>& recorded_action,
                                 double velocity_tolerance, double gripper_tolerance);

std::string toString(const ExpertPhase& phase);  // "carry" or "close+2"

}  // namespace contrast
}  // namespace ftncfm
