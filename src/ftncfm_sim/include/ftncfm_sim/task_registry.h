// The benchmark's tasks: 3 families (reach, push, pick_place) over one shared object pool. A task
// is data (key object, reference object, relation, phrasings, episode cap); success predicates
// (success.h) and the expert (expert_policy.h) follow from the relation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_sim/scene_spec.h"

namespace ftncfm {
namespace sim {

struct TaskInfo {
  std::string name;    // e.g. "pick_ball_into_bowl"
  std::string family;  // "reach", "push", "pick_place"
  std::string key_object;
  std::string reference_object;        // "" for reach
  std::string relation;                // "touch", "left_of", "right_of", "in_front_of", "in", "on"
  std::vector<std::string> phrasings;  // [0] is the canonical instruction
  int max_steps = 100;                 // episode cap at 10 Hz
  const std::string& canonicalInstruction() const { return phrasings.front(); }
};

const std::vector<TaskInfo>& taskRegistry();
const TaskInfo& findTask(const std::string& name);  // throws std::invalid_argument listing names
std::vector<std::string> taskNames();

// Seeds: demonstrations use seeds below kEvaluationSeedBase, evaluation seeds start at it.
constexpr uint64_t kDemoSeedLimit = 1000000;
constexpr uint64_t kEvaluationSeedBase = 1000000000;

// A randomized scene of the task: phrasing, gripper start, key/reference placement (reachable,
// relation initially false) and 2-3 distractors from the pool, all drawn from the seed.
SceneSpec makeScene(const std::string& task, uint64_t seed);

}  // namespace sim
}  // namespace ftncfm
