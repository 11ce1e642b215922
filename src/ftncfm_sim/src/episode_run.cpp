#include "ftncfm_sim/episode_run.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ftncfm {
namespace sim {

namespace {
int episodeCap(const SimEnv& env, int max_steps) {
  if (max_steps < 0)
    throw std::invalid_argument("EpisodeRun: max_steps must be >= 0 (0 = the task's cap), got " +
                                std::to_string(max_steps));
  return max_steps > 0 ? std::min(max_steps, env.maxSteps()) : env.maxSteps();
}
}  // namespace

EpisodeRun::EpisodeRun(SimEnv& env, int max_steps) : env_(env), cap_(episodeCap(env, max_steps)) {
  env_.reset();
}

Observation EpisodeRun::observe() { return env_.observe(); }

void EpisodeRun::apply(const std::vector<float>& action) {
  if (done())
    throw std::logic_error("EpisodeRun::apply: the episode of " + env_.spec().task + " seed " +
                           std::to_string(env_.spec().seed) + " is over after " +
                           std::to_string(steps_) + " steps");
  env_.step(action);
  ++steps_;
  success_ = env_.success();
}

}  // namespace sim
}  // namespace ftncfm
