// Mid-episode states for the counterexample tests, made without bags: the scripted expert runs in
// the simulator from makeScene(task, seed) for some steps; the state there (objects at their
// poses, joints) and the expert's next action are what a recorded sample holds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_contrast/counterexample_template.h"
#include "ftncfm_contrast/scene_resolution.h"
#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/sim_env.h"
#include "ftncfm_sim/task_registry.h"
#include "test_data.h"

namespace ftncfm {
namespace contrast {
namespace testing {

// One task per family.
inline const std::vector<std::string>& familyTasks() {
  static const std::vector<std::string> tasks = {"reach_red_cube", "push_red_cube_left_of_plate",
                                                 "pick_ball_into_bowl"};
  return tasks;
}

inline sim::RenderOptions noRendering() {
  sim::RenderOptions o;
  o.backend = "none";
  return o;
}

struct ExpertState {
  sim::SceneSpec scene;        // objects at their poses at the step
  std::vector<double> joints;  // manipulator joints there
  std::vector<float> action;   // the expert's action there (the recorded label A)
  std::string phase;           // the expert's phase after choosing it
  int step = 0;
};

inline ExpertState expertStateAt(const std::string& task, uint64_t seed, int step) {
  sim::SimEnv env(sim::makeScene(task, seed), noRendering());
  sim::ExpertPolicy expert(&env);
  expert.reset(env.spec().instruction);
  for (int k = 0; k < step; ++k) env.step(expert.act(env.observe()));
  ExpertState s;
  s.scene = env.currentSpec();
  s.joints = env.jointPositions();
  s.action = expert.act(env.observe());
  s.phase = expert.phase();
  s.step = step;
  return s;
}

inline InstructionParse parseOf(const std::string& instruction) {
  const ParseResult r = defaultParser().parse(instruction);
  if (!r.ok()) throw std::runtime_error("test parse of '" + instruction + "': " + r.error().reason);
  return r.value();
}

// A template context over a state, key and reference resolved from the parse; it refers to its
// arguments, which must outlive it.
inline TemplateContext contextOf(const InstructionParse& parse, const ExpertState& state,
                                 const TemplateParams& params, uint64_t seed = 1) {
  const Lexicon& lexicon = defaultParser().lexicon();
  const auto key = resolveSceneObject(parse.key, state.scene, lexicon);
  if (!key.ok()) throw std::runtime_error("test key: " + key.error());
  std::string reference;
  if (parse.reference) {
    const auto ref = resolveSceneObject(*parse.reference, state.scene, lexicon);
    if (!ref.ok()) throw std::runtime_error("test reference: " + ref.error());
    reference = ref.value().name;
  }
  return TemplateContext{parse,     lexicon, state.scene, state.joints, key.value().name,
                         reference, params,  seed};
}

}  // namespace testing
}  // namespace contrast
}  // namespace ftncfm
