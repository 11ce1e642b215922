// Closed-loop evaluation: roll a policy out on every task from fixed evaluation seeds (disjoint
// from demonstration seeds), resumable through a JSONL file of per-episode results.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_sim/sim_env.h"
#include "ftncfm_sim/task_registry.h"
#include "ftncfm_core/policy.h"

namespace ftncfm {
namespace sim {

// Called before each step with the observation the policy acted on and its action.
using StepCallback =
    std::function<void(int step, const Observation& obs, const std::vector<float>& action)>;

struct EpisodeResult {
  std::string policy, task;
  std::string policy_id;  // what made the episode (a checkpoint's checksum); "" = not recorded
  uint64_t seed = 0;
  bool success = false;
  int steps = 0;      // control steps taken (success ends the episode early)
  double wall_s = 0;  // wall time of the rollout (simulate + render + policy)
  std::string toJsonLine() const;
  static EpisodeResult fromJsonLine(const std::string& line);  // throws naming the problem
};

// Rolls out one episode on env's current scene (an EpisodeRun, episode_run.h): reset,
// policy.reset(instruction), then act/step until success() or the cap (max_steps > 0 lowers the
// task's cap).
EpisodeResult runEpisode(SimEnv& env, Policy& policy, const StepCallback& on_step = {},
                         int max_steps = 0);

// Makes the policy for one episode; env is the episode's environment (experts read it).
using PolicyFactory = std::function<std::unique_ptr<Policy>(const SimEnv& env, uint64_t seed)>;

struct EvaluationOptions {
  std::vector<std::string> tasks;  // empty: every registered task
  int episodes_per_task = 100;
  uint64_t seed_base = kEvaluationSeedBase;  // episode i uses seed_base + i
  std::string results_jsonl;  // "" = no resume file; else finished episodes are skipped
  // Identity of the policy (a checkpoint's checksum), written with every episode. Resuming, an
  // episode of the same name made by another id is an error (a retrained seed must not inherit
  // the old episodes); one without an id (an older file) is taken, with a warning.
  std::string policy_id;
  RenderOptions render;
  int max_steps = 0;  // > 0: every episode ends after at most this many steps (below the task's cap)
  bool verbose = false;  // print one line per episode to stderr
  // "" = none; else one CSV row per step of every episode run now (not of resumed ones): the
  // gripper and key object positions, the policy's action and the expert's action on the same
  // state, to see where a policy leaves the demonstrated behaviour (step_trace.h).
  std::string trace_csv;
};

struct TaskSummary {
  int episodes = 0;
  double success_rate = 0, mean_steps = 0, wall_s = 0;
};

struct EvaluationReport {
  std::string policy;
  std::map<std::string, TaskSummary> tasks;
  double mean_success_rate = 0;
  double total_wall_s = 0;
  std::string toJson() const;
  std::string table() const;  // a printable table
};

EvaluationReport evaluate(const std::string& policy_name, const PolicyFactory& factory,
                          const EvaluationOptions& options);

}  // namespace sim
}  // namespace ftncfm
