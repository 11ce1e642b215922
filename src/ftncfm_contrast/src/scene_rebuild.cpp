#include "ftncfm_contrast/scene_rebuild.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "ftncfm_core/image_resize.h"

namespace ftncfm::contrast {
namespace {

// The manipulator's joint names are the same in every scene; SimEnv only tells them from an
// instance, so one physics-only environment of the first spec asks once.
const std::vector<std::string>& manipulatorJoints(const sim::SceneSpec& spec) {
  static const std::vector<std::string> names = [&] {
    sim::RenderOptions physics_only;
    physics_only.backend = "none";
    return sim::SimEnv(spec, physics_only).jointNames();
  }();
  return names;
}

std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out.empty() ? "none" : out;
}

}  // namespace

RebuiltScene rebuildScene(const Dataset& data, size_t sample_index) {
  if (sample_index >= data.samples.size()) {
    throw std::out_of_range("rebuildScene: sample index " + std::to_string(sample_index) +
                            " outside the data set's " + std::to_string(data.samples.size()));
  }
  const Sample& s = data.samples[sample_index];
  const std::string where = "rebuildScene: sample " + s.id.str();
  const std::string key = s.id.bag + "/" + std::to_string(s.id.episode);
  const auto spec_it = data.scene_specs.find(key);
  if (spec_it == data.scene_specs.end()) {
    throw std::invalid_argument(where + " has no scene spec (episode " + key +
                                " recorded none, so it is not rebuildable)");
  }
  if (s.scene_state.empty()) {
    throw std::invalid_argument(where +
                                " has no scene state (its bag recorded no object poses on /tf, "
                                "or the cache predates version 3)");
  }
  RebuiltScene out;
  try {
    out.spec = sim::SceneSpec::fromJson(spec_it->second);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": scene spec of episode " + key + ": " + e.what());
  }

  std::map<std::string, const ObjectPose*> recorded;
  for (const ObjectPose& pose : s.scene_state.objects) recorded[pose.name] = &pose;
  std::vector<std::string> in_spec, missing, extra;
  for (const auto& o : out.spec.objects) {
    in_spec.push_back(o.name);
    if (!recorded.count(o.name)) missing.push_back(o.name);
  }
  for (const auto& [name, pose] : recorded) {
    if (!out.spec.hasObject(name)) extra.push_back(name);
  }
  if (!missing.empty() || !extra.empty()) {
    throw std::invalid_argument(where + ": recorded objects do not match the scene spec's (" +
                                listed(in_spec) + "): no pose for " + listed(missing) +
                                "; poses of objects not in the spec: " + listed(extra));
  }
  for (auto& o : out.spec.objects) {
    o.pos = recorded.at(o.name)->pos;
    o.quat = recorded.at(o.name)->quat;
  }

  const std::vector<double>& joints = s.scene_state.joint_positions;
  if (joints.size() != data.state_names.size()) {
    throw std::invalid_argument(where + ": scene state has " + std::to_string(joints.size()) +
                                " joint positions for " + std::to_string(data.state_names.size()) +
                                " state names");
  }
  for (const std::string& name : manipulatorJoints(out.spec)) {
    const auto it = std::find(data.state_names.begin(), data.state_names.end(), name);
    if (it == data.state_names.end()) {
      throw std::invalid_argument(where + ": the data set's state (" + listed(data.state_names) +
                                  ") has no manipulator joint '" + name + "'");
    }
    out.joint_positions.push_back(joints[static_cast<size_t>(it - data.state_names.begin())]);
  }
  return out;
}

SceneRenderer::SceneRenderer(const sim::RenderOptions& options) : options_(options) {
  if (options.backend == "none") {
    throw std::invalid_argument("SceneRenderer needs a rendering back-end, not 'none'");
  }
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::place(const sim::SceneSpec& spec, const std::vector<double>& joint_positions) {
  if (!env_) {
    env_ = std::make_unique<sim::SimEnv>(spec, options_);
  } else {
    env_->rebuild(spec, /*keep_state=*/false);
  }
  // Objects are at the spec's poses now (the rebuild resets to them); the joints come last, so
  // the fingers take their recorded opening, not the reset's.
  env_->setState(joint_positions, {});
}

Image SceneRenderer::render(const sim::SceneSpec& spec, const std::vector<double>& joint_positions,
                            int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("SceneRenderer::render: image size " + std::to_string(width) +
                                " x " + std::to_string(height) + " is not positive");
  }
  place(spec, joint_positions);
  return resizeImage(env_->render(), width, height);
}

sim::SimEnv& SceneRenderer::env() {
  if (!env_) throw std::logic_error("SceneRenderer::env: nothing placed or rendered yet");
  return *env_;
}

}  // namespace ftncfm::contrast
