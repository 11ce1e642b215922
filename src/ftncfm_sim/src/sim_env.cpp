#include "ftncfm_sim/sim_env.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ftncfm_sim/mjcf_builder.h"
#include "ftncfm_sim/model_loader.h"
#include "ftncfm_sim/mujoco_errors.h"
#include "ftncfm_sim/success.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace sim {

namespace {

const std::vector<std::string> kJointNames = {"ee_x", "ee_y", "ee_z", "finger_left",
                                              "finger_right"};
// Anti-windup: a position target never leads its joint by more than this (a blocked gripper
// does not store up motion).
constexpr double kMaxTargetLead = 0.03;

int requireId(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::invalid_argument("scene model has no element '" + name + "'");
  return id;
}

}  // namespace

SimEnv::SimEnv(const SceneSpec& spec, const RenderOptions& options) : options_(options) {
  installMujocoErrorHandlers();
  load(spec);
}

SimEnv::~SimEnv() {
  renderer_.reset();
  freeModel();
}

void SimEnv::freeModel() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
  data_ = nullptr;
  model_ = nullptr;
}

void SimEnv::load(const SceneSpec& spec) {
  const std::string xml = buildMjcf(spec, options_.width, options_.height);
  mjModel* model = compileMjcf(xml, "scene " + spec.task + "/" + std::to_string(spec.seed));
  freeModel();
  spec_ = spec;
  model_ = model;
  data_ = mj_makeData(model_);
  joint_names_ = kJointNames;
  joint_qpos_.clear();
  joint_dof_.clear();
  for (const auto& n : joint_names_) {
    const int j = requireId(model_, mjOBJ_JOINT, n);
    joint_qpos_.push_back(model_->jnt_qposadr[j]);
    joint_dof_.push_back(model_->jnt_dofadr[j]);
  }
  z_dof_ = joint_dof_[2];
  lifted_mass_ = model_->body_subtreemass[requireId(model_, mjOBJ_BODY, "gripper")];
  ee_site_ = requireId(model_, mjOBJ_SITE, kEndEffectorSite);
  for (const auto& o : spec_.objects) requireId(model_, mjOBJ_JOINT, o.name + "_joint");
  if (options_.backend != "none") {
    if (renderer_)
      renderer_->setModel(model_);
    else
      renderer_ = std::make_unique<Renderer>(model_, kCameraName, options_);
  }
  reset();
}

void SimEnv::reset() {
  mj_resetData(model_, data_);
  std::map<std::string, Pose> poses;
  for (const auto& o : spec_.objects) poses[o.name] = Pose{o.pos, o.quat};
  const auto& g = spec_.gripper_start;
  setState({g[0], g[1], g[2], 0.0, 0.0}, poses);
  steps_ = 0;
  data_->time = 0;
}

void SimEnv::syncTargetsToJoints() {
  for (int i = 0; i < 3; ++i) target_[i] = data_->qpos[joint_qpos_[i]];
  for (int i = 0; i < 5; ++i) data_->ctrl[i] = data_->qpos[joint_qpos_[i]];
}

void SimEnv::setState(const std::vector<double>& joint_positions,
                      const std::map<std::string, Pose>& object_poses) {
  if (joint_positions.size() != joint_qpos_.size())
    throw std::invalid_argument("setState: expected " + std::to_string(joint_qpos_.size()) +
                                " joint positions, got " + std::to_string(joint_positions.size()));
  for (size_t i = 0; i < joint_qpos_.size(); ++i) data_->qpos[joint_qpos_[i]] = joint_positions[i];
  for (const auto& kv : object_poses) {
    if (!spec_.hasObject(kv.first))
      throw std::invalid_argument("setState: scene has no object '" + kv.first + "'");
    const int j = requireId(model_, mjOBJ_JOINT, kv.first + "_joint");
    mjtNum* q = data_->qpos + model_->jnt_qposadr[j];
    for (int k = 0; k < 3; ++k) q[k] = kv.second.pos[k];
    for (int k = 0; k < 4; ++k) q[3 + k] = kv.second.quat[k];
    mju_normalize4(q + 3);
  }
  mju_zero(data_->qvel, model_->nv);
  mju_zero(data_->qacc_warmstart, model_->nv);
  syncTargetsToJoints();
  mj_forward(model_, data_);
}

void SimEnv::step(const std::vector<float>& action) {
  if (action.size() != static_cast<size_t>(kActionSize))
    throw std::invalid_argument("step: action must have 4 values [vx, vy, vz, gripper], got " +
                                std::to_string(action.size()));
  for (float a : action)
    if (!std::isfinite(a)) throw std::invalid_argument("step: action holds a non-finite value");
  using W = Workspace;
  const double lo[3] = {-W::kGripperHalfX, -W::kGripperHalfY, W::kGripperMinZ};
  const double hi[3] = {W::kGripperHalfX, W::kGripperHalfY, W::kGripperMaxZ};
  for (int i = 0; i < 3; ++i) {
    const double v = std::clamp(static_cast<double>(action[i]), -kMaxSpeed, kMaxSpeed);
    const double q = data_->qpos[joint_qpos_[i]];
    double t = target_[i] + v * kControlPeriod;
    t = std::clamp(t, q - kMaxTargetLead, q + kMaxTargetLead);
    target_[i] = std::clamp(t, lo[i], hi[i]);
    data_->ctrl[i] = target_[i];
  }
  const double g = std::clamp(static_cast<double>(action[3]), -1.0, 1.0);
  const double finger = 0.5 * (g + 1.0) * W::kFingerTravel;
  data_->ctrl[3] = finger;
  data_->ctrl[4] = finger;
  const int substeps = static_cast<int>(std::lround(kControlPeriod / model_->opt.timestep));
  mju_zero(data_->qfrc_applied, model_->nv);
  data_->qfrc_applied[z_dof_] = lifted_mass_ * -model_->opt.gravity[2];
  for (int s = 0; s < substeps; ++s) mj_step(model_, data_);
  ++steps_;
}

Observation SimEnv::observe() {
  Observation obs;
  if (renderer_) obs.image = renderer_->render(model_, data_);
  obs.instruction = spec_.instruction;
  obs.state = state();
  return obs;
}

Image SimEnv::render() {
  if (!renderer_) throw std::logic_error("render: this environment was made with backend none");
  return renderer_->render(model_, data_);
}

std::string SimEnv::renderBackend() const { return renderer_ ? renderer_->backend() : "none"; }

std::vector<double> SimEnv::jointPositions() const {
  std::vector<double> q;
  for (int a : joint_qpos_) q.push_back(data_->qpos[a]);
  return q;
}

std::vector<double> SimEnv::jointVelocities() const {
  std::vector<double> v;
  for (int a : joint_dof_) v.push_back(data_->qvel[a]);
  return v;
}

std::vector<float> SimEnv::state() const {
  std::vector<float> s;
  for (double q : jointPositions()) s.push_back(static_cast<float>(q));
  return s;
}

Pose SimEnv::endEffectorPose() const {
  Pose p;
  for (int k = 0; k < 3; ++k) p.pos[k] = data_->site_xpos[3 * ee_site_ + k];
  mjtNum q[4];
  mju_mat2Quat(q, data_->site_xmat + 9 * ee_site_);
  for (int k = 0; k < 4; ++k) p.quat[k] = q[k];
  return p;
}

Pose SimEnv::objectPose(const std::string& name) const {
  const int b = requireId(model_, mjOBJ_BODY, name);
  Pose p;
  for (int k = 0; k < 3; ++k) p.pos[k] = data_->xpos[3 * b + k];
  for (int k = 0; k < 4; ++k) p.quat[k] = data_->xquat[4 * b + k];
  return p;
}

std::map<std::string, Pose> SimEnv::objectPoses() const {
  std::map<std::string, Pose> poses;
  for (const auto& o : spec_.objects) poses[o.name] = objectPose(o.name);
  return poses;
}

bool SimEnv::success() const { return taskSucceeded(*this); }

double SimEnv::simTime() const { return data_->time; }

int SimEnv::maxSteps() const {
  for (const auto& t : taskRegistry())
    if (t.name == spec_.task) return t.max_steps;
  return 100;
}

CameraIntrinsics SimEnv::cameraIntrinsics() const {
  const int cam = requireId(model_, mjOBJ_CAMERA, kCameraName);
  return sim::cameraIntrinsics(model_->cam_fovy[cam], options_.width, options_.height);
}

SceneSpec SimEnv::currentSpec() const {
  SceneSpec s = spec_;
  for (auto& o : s.objects) {
    const Pose p = objectPose(o.name);
    o.pos = p.pos;
    o.quat = p.quat;
  }
  return s;
}

void SimEnv::rebuild(const SceneSpec& spec, bool keep_state) {
  const std::vector<double> joints = jointPositions();
  const int steps = steps_;
  const double time = data_->time;
  load(spec);
  if (keep_state) {
    setState(joints, {});
    steps_ = steps;
    data_->time = time;
  }
}

bool SimEnv::touches(const std::string& object, bool require_both_fingers) const {
  const int body = requireId(model_, mjOBJ_BODY, object);
  const int left = requireId(model_, mjOBJ_BODY, "finger_left");
  const int right = requireId(model_, mjOBJ_BODY, "finger_right");
  const int palm = requireId(model_, mjOBJ_BODY, "gripper");
  bool touch_left = false, touch_right = false, touch_palm = false;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if (c.dist > 0.002) continue;
    const int b1 = model_->geom_bodyid[c.geom1], b2 = model_->geom_bodyid[c.geom2];
    int other = -1;
    if (b1 == body) other = b2;
    if (b2 == body) other = b1;
    if (other == left) touch_left = true;
    if (other == right) touch_right = true;
    if (other == palm) touch_palm = true;
  }
  if (require_both_fingers) return touch_left && touch_right;
  return touch_left || touch_right || touch_palm;
}

bool SimEnv::gripperTouches(const std::string& object) const { return touches(object, false); }
bool SimEnv::isGrasped(const std::string& object) const { return touches(object, true); }

}  // namespace sim
}  // namespace ftncfm
