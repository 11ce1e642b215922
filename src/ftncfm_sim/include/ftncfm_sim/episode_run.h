// One closed-loop episode on a SimEnv, step by step: what the library evaluator (runEpisode) and
// the ROS simulator node (sim_node) both drive, so an action sequence gives the same observations,
// steps and outcome whether the policy runs in process or over topics.
#pragma once

#include <vector>

#include "ftncfm_core/sample.h"
#include "ftncfm_sim/sim_env.h"

namespace ftncfm {
namespace sim {

class EpisodeRun {
 public:
  // Resets env to its spec's initial state. max_steps > 0 caps the episode below the task's cap
  // (env.maxSteps()); 0 keeps the task's cap. Throws std::invalid_argument on max_steps < 0.
  explicit EpisodeRun(SimEnv& env, int max_steps = 0);

  // The observation the policy acts on at the current step (rendered image, instruction, state).
  Observation observe();
  // Applies the action for one control period; ends the episode on success or at the cap.
  // Throws std::logic_error once the episode is over (and SimEnv::step's errors on a bad action).
  void apply(const std::vector<float>& action);

  bool done() const { return success_ || steps_ >= cap_; }
  bool success() const { return success_; }
  int steps() const { return steps_; }  // control steps taken
  int cap() const { return cap_; }
  SimEnv& env() { return env_; }

 private:
  SimEnv& env_;
  int cap_;
  int steps_ = 0;
  bool success_ = false;
};

}  // namespace sim
}  // namespace ftncfm
