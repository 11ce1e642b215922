#include "ftncfm_sim/step_trace.h"

#include <limits>
#include <stdexcept>

#include "ftncfm_sim/expert_policy.h"

namespace ftncfm {
namespace sim {

namespace {
template <typename T>
void writeExact(std::ostream& out, T value) {
  out.precision(std::numeric_limits<T>::max_digits10);
  out << ',' << value;
}
}  // namespace

StepTrace::StepTrace(const std::string& path) : path_(path), out_(path) {
  if (!out_) throw std::runtime_error("cannot write trace '" + path + "'");
  out_ << "policy,task,seed,step,ee_x,ee_y,ee_z,key_x,key_y,key_z,action_vx,action_vy,"
          "action_vz,action_gripper,expert_vx,expert_vy,expert_vz,expert_gripper\n";
}

StepTrace::~StepTrace() = default;

void StepTrace::beginEpisode(const SimEnv& env, const std::string& policy_name) {
  env_ = &env;
  policy_ = policy_name;
  shadow_ = std::make_unique<ExpertPolicy>(&env);
  shadow_->reset(env.spec().instruction);
}

void StepTrace::record(int step, const Observation& obs, const std::vector<float>& action) {
  if (!env_) throw std::logic_error("StepTrace::record outside an episode (" + path_ + ")");
  const SceneSpec& spec = env_->spec();
  const std::vector<float> expert = shadow_->act(obs);
  out_ << policy_ << ',' << spec.task << ',' << spec.seed << ',' << step;
  for (double v : env_->endEffectorPose().pos) writeExact(out_, v);
  for (double v : env_->objectPose(spec.key_object).pos) writeExact(out_, v);
  for (float v : action) writeExact(out_, v);
  for (float v : expert) writeExact(out_, v);
  out_ << '\n';
}

void StepTrace::endEpisode() {
  out_.flush();
  if (!out_) throw std::runtime_error("writing trace '" + path_ + "' failed");
  env_ = nullptr;
  shadow_.reset();
}

}  // namespace sim
}  // namespace ftncfm
