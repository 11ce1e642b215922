// The scripted expert: reads privileged state (object poses) from the environment and drives a
// few phases with proportional control, the same strategy on every seed (smooth, no dithering),
// so a learned policy can imitate it.
//   reach:      close the gripper, fly above the key object, descend onto it.
//   push:       go above a point behind the object, descend, push it towards a goal point
//               beside the reference, steering laterally; re-approach if it slips off.
//   pick_place: open, descend around the object, close, lift, carry above the reference, lower,
//               open, retreat; retry the grasp if the object did not come up.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_sim/sim_env.h"
#include "ftncfm_core/policy.h"

namespace ftncfm {
namespace sim {

class ExpertPolicy : public Policy {
 public:
  explicit ExpertPolicy(const SimEnv* env) : env_(env) {}
  void reset(const std::string& instruction) override;
  std::vector<float> act(const Observation& obs) override;
  std::string name() const override { return "expert"; }
  std::string phase() const { return phase_; }  // for logging and tests
  // Continues from a phase instead of the start, e.g. the phase inferred for a recorded state (the
  // counterexample oracle); throws std::invalid_argument naming the phase and the family's phases.
  void resumeAt(const std::string& phase, int phase_steps = 0);
  // Every phase of a family's strategy ("reach", "push", "pick_place"), "start" first.
  static const std::vector<std::string>& phases(const std::string& family);

 private:
  std::vector<float> reach();
  std::vector<float> push();
  std::vector<float> pickPlace();
  // Proportional velocity towards a fingertip target, clipped to the action limits.
  std::vector<float> towards(double x, double y, double z, float gripper) const;
  void enter(const std::string& phase);

  const SimEnv* env_;
  std::string phase_;
  int phase_steps_ = 0;
};

}  // namespace sim
}  // namespace ftncfm
