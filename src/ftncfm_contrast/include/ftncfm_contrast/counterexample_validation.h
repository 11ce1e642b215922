// Validation of a template's edit on the rebuilt scene (issue 11 item 2): an edit is a
// counterexample only if the simulator confirms it, never by assumption:
//   1. the edited MJCF loads;
//   2. no body the edit changed interpenetrates another, before or after a settling step;
//   3. the key object and every changed body project into the camera image;
//   4. the scene contradicts the instruction at the recorded state: the instruction's key phrase
//      names no object or several in the edited scene, or else the scripted expert (in every phase
//      consistent with the recorded action on the unmodified scene, expert_oracle.h) acts
//      differently from the recorded action A by more than the thresholds.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_contrast/counterexample_template.h"
#include "ftncfm_contrast/expert_oracle.h"
#include "ftncfm_sim/sim_env.h"

namespace ftncfm {
namespace contrast {

struct ValidationParams {
  double action_threshold = 0.05;     // m/s: expert velocity difference that contradicts A
  double gripper_threshold = 1.0;     // gripper command difference that contradicts A (open vs
                                      // close is 2)
  double reproduce_tolerance = 0.02;  // m/s: phases this close to A on the unmodified scene (and
  double gripper_reproduce_tolerance = 0.5;  // this close in gripper command) are the ones the
                                             // expert may have been in
  double max_penetration = 0.005;            // m: deepest contact allowed for a changed body
  int settle_steps = 3;  // control periods with the arm held and A's gripper command (0.3 s:
                         // long enough for an object that lost its grip to land)
};

struct ValidationResult {
  bool valid = false;
  std::string reason;  // why it is, or is not, a counterexample
  // Smallest velocity difference between the expert's edited-scene action (over the consistent
  // phases) and A, m/s; NaN when the expert was not consulted.
  double action_difference = 0;
};

// Puts a scene into the environment at the recorded state: rebuilds it from the spec (objects at
// the spec's poses), sets the manipulator joints, then settles for settle_steps control periods
// with zero velocity and the recorded gripper command. Throws what the rebuild throws.
void placeScene(sim::SimEnv& env, const sim::SceneSpec& scene,
                const std::vector<double>& joint_positions, float gripper_command,
                int settle_steps);

// `context.scene` is the unmodified scene at the recorded state (joint_positions, recorded_action
// = the expert's label A there). The environment may hold any scene on entry; on return it holds
// the edited scene placed by placeScene (render V' from it) when the edit loads.
ValidationResult validateCounterexample(sim::SimEnv& env, const sim::SceneSpec& edited,
                                        const std::vector<double>& joint_positions,
                                        const std::vector<float>& recorded_action,
                                        const TemplateContext& context,
                                        const ValidationParams& params);

// Names of the edited scene's objects that are new or differ from the original's same-named
// object in shape, size, color or pose.
std::vector<std::string> changedObjects(const sim::SceneSpec& original,
                                        const sim::SceneSpec& edited);

}  // namespace contrast
}  // namespace ftncfm
