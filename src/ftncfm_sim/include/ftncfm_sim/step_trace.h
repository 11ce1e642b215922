// The per-step trace of closed-loop episodes (ftncfm_evaluate --trace-csv, sim_node's trace_csv):
// one CSV row per step with the gripper and key object positions, the policy's action and the
// action a shadow expert takes on the same state, to see where a policy leaves the demonstrated
// behaviour. Numbers are written with max_digits10 digits, so a row reads back to the same bits
// and two traces are equal as text exactly when their values are bitwise equal.
#pragma once

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_core/sample.h"
#include "ftncfm_sim/sim_env.h"

namespace ftncfm {
namespace sim {

class ExpertPolicy;

class StepTrace {
 public:
  // Creates (truncates) the file and writes the header; throws std::runtime_error naming it.
  explicit StepTrace(const std::string& path);
  ~StepTrace();

  // Starts an episode on env (already reset): rows name policy_name, and the shadow expert starts
  // its phases here, so its action is what a demonstrator would have done from the visited state.
  void beginEpisode(const SimEnv& env, const std::string& policy_name);
  // The row of one step, before the action is applied. Throws std::logic_error outside an episode.
  void record(int step, const Observation& obs, const std::vector<float>& action);
  void endEpisode();  // flushes

 private:
  std::string path_;
  std::ofstream out_;
  const SimEnv* env_ = nullptr;
  std::unique_ptr<ExpertPolicy> shadow_;
  std::string policy_;
};

}  // namespace sim
}  // namespace ftncfm
