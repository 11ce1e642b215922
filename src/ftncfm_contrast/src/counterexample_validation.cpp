#include "ftncfm_contrast/counterexample_validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>

#include "ftncfm_contrast/scene_resolution.h"
#include "ftncfm_sim/mjcf_builder.h"

namespace ftncfm {
namespace contrast {

namespace {

std::string metres(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4f", v);
  return text;
}

bool sameObject(const sim::ObjectSpec& a, const sim::ObjectSpec& b) {
  return a.shape == b.shape && a.size == b.size && a.color == b.color && a.rgba == b.rgba &&
         a.pos == b.pos && a.quat == b.quat;
}

std::string bodyName(const mjModel* m, int body) {
  const char* n = mj_id2name(m, mjOBJ_BODY, body);
  return n ? n : "body " + std::to_string(body);
}

// The deepest contact of one of `bodies` with anything, as "a and b overlap by X m"; "" if none
// is deeper than max_penetration.
std::string deepestPenetration(const sim::SimEnv& env, const std::vector<std::string>& bodies,
                               double max_penetration) {
  const mjModel* m = env.model();
  const mjData* d = env.data();
  std::set<int> ids;
  for (const auto& b : bodies) ids.insert(mj_name2id(m, mjOBJ_BODY, b.c_str()));
  double deepest = max_penetration;
  std::string what;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    if (!ids.count(b1) && !ids.count(b2)) continue;
    if (-c.dist > deepest) {
      deepest = -c.dist;
      what = bodyName(m, b1) + " and " + bodyName(m, b2) + " overlap by " + metres(deepest) + " m";
    }
  }
  return what;
}

// "" when the body's centre projects into the camera image, else why not.
std::string outOfView(const sim::SimEnv& env, const std::string& body) {
  const mjModel* m = env.model();
  const mjData* d = env.data();
  const int cam = mj_name2id(m, mjOBJ_CAMERA, sim::kCameraName);
  const int b = mj_name2id(m, mjOBJ_BODY, body.c_str());
  if (cam < 0 || b < 0)
    return "the model has no camera '" + std::string(sim::kCameraName) + "' or no body '" + body +
           "'";
  double rel[3], local[3];
  for (int k = 0; k < 3; ++k) rel[k] = d->xpos[3 * b + k] - d->cam_xpos[3 * cam + k];
  const mjtNum* r = d->cam_xmat + 9 * cam;  // columns: the camera's axes in world coordinates
  for (int j = 0; j < 3; ++j) local[j] = r[j] * rel[0] + r[3 + j] * rel[1] + r[6 + j] * rel[2];
  const double depth = -local[2];  // MuJoCo cameras look along their -z axis
  if (depth <= 0) return body + " is behind the camera";
  const sim::CameraIntrinsics k = env.cameraIntrinsics();
  const double u = k.cx + k.fx * local[0] / depth, v = k.cy - k.fy * local[1] / depth;
  if (u < 0 || u >= k.width || v < 0 || v >= k.height) {
    char text[160];
    std::snprintf(text, sizeof(text), "%s projects to pixel (%.1f, %.1f), outside the %dx%d image",
                  body.c_str(), u, v, k.width, k.height);
    return text;
  }
  return "";
}

ValidationResult invalid(const std::string& reason) {
  ValidationResult r;
  r.valid = false;
  r.reason = reason;
  r.action_difference = std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace

std::vector<std::string> changedObjects(const sim::SceneSpec& original,
                                        const sim::SceneSpec& edited) {
  std::vector<std::string> changed;
  for (const auto& o : edited.objects)
    if (!original.hasObject(o.name) || !sameObject(o, original.object(o.name)))
      changed.push_back(o.name);
  return changed;
}

void placeScene(sim::SimEnv& env, const sim::SceneSpec& scene,
                const std::vector<double>& joint_positions, float gripper_command,
                int settle_steps) {
  if (settle_steps < 0) throw std::invalid_argument("placeScene: settle_steps must be >= 0");
  env.rebuild(scene, true);
  env.setState(joint_positions, {});
  for (int s = 0; s < settle_steps; ++s) env.step({0.0f, 0.0f, 0.0f, gripper_command});
}

ValidationResult validateCounterexample(sim::SimEnv& env, const sim::SceneSpec& edited,
                                        const std::vector<double>& joint_positions,
                                        const std::vector<float>& recorded_action,
                                        const TemplateContext& context,
                                        const ValidationParams& params) {
  if (recorded_action.size() != static_cast<size_t>(sim::kActionSize))
    throw std::invalid_argument("validateCounterexample: the recorded action must have " +
                                std::to_string(sim::kActionSize) + " values, got " +
                                std::to_string(recorded_action.size()));
  const float gripper = recorded_action[3];
  // The expert's phases at the unmodified recorded state, before the edit replaces it.
  placeScene(env, context.scene, joint_positions, gripper, params.settle_steps);
  const PhaseInference phases = inferExpertPhases(env, recorded_action, params.reproduce_tolerance,
                                                  params.gripper_reproduce_tolerance);

  try {
    env.rebuild(edited, true);
  } catch (const std::exception& e) {
    return invalid(std::string("the edited scene does not load: ") + e.what());
  }
  env.setState(joint_positions, {});
  // An unchanged copy goes through every check too: the oracle, not a shortcut, rejects it.
  const std::vector<std::string> changed = changedObjects(context.scene, edited);
  std::string overlap = deepestPenetration(env, changed, params.max_penetration);
  if (!overlap.empty()) return invalid("interpenetration in the edited state: " + overlap);
  for (int s = 0; s < params.settle_steps; ++s) env.step({0.0f, 0.0f, 0.0f, gripper});
  overlap = deepestPenetration(env, changed, params.max_penetration);
  if (!overlap.empty()) return invalid("interpenetration after settling: " + overlap);
  std::vector<std::string> visible = changed;
  if (edited.hasObject(edited.key_object)) visible.push_back(edited.key_object);
  for (const auto& body : visible) {
    const std::string why = outOfView(env, body);
    if (!why.empty()) return invalid("not in the camera's view: " + why);
  }

  const std::string phrase = context.parse.words(context.parse.key.span);
  const auto resolved = resolveSceneObject(context.parse.key, edited, context.lexicon);
  ValidationResult result;
  result.action_difference = std::numeric_limits<double>::quiet_NaN();
  if (!resolved.ok()) {
    result.valid = true;
    result.reason =
        "the instruction's '" + phrase + "' no longer names one object: " + resolved.error();
    return result;
  }
  if (resolved.value().name != context.key_object) {
    result.valid = true;
    result.reason = "the instruction's '" + phrase + "' now names " + resolved.value().name +
                    " instead of " + context.key_object;
    return result;
  }
  if (phases.consistent.empty()) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "the expert does not reproduce the recorded action on the unmodified scene "
                  "(closest phase %s differs by %.3f m/s, gripper %.2f)",
                  toString(phases.closest).c_str(), phases.difference.velocity,
                  phases.difference.gripper);
    return invalid(text);
  }
  // A contradiction whichever consistent phase the expert was in.
  double smallest = std::numeric_limits<double>::infinity();
  std::string agreeing;
  for (const auto& phase : phases.consistent) {
    const ActionDifference d = actionDifference(expertAction(env, phase), recorded_action);
    smallest = std::min(smallest, d.velocity);
    const bool contradicts =
        d.velocity > params.action_threshold || d.gripper > params.gripper_threshold;
    if (!contradicts && agreeing.empty()) agreeing = toString(phase);
  }
  result.action_difference = smallest;
  char text[240];
  if (!agreeing.empty()) {
    std::snprintf(text, sizeof(text),
                  "the expert (phase %s) still acts as recorded in the edited scene (velocity "
                  "difference %.3f m/s <= %.3f)",
                  agreeing.c_str(), smallest, params.action_threshold);
    result.valid = false;
    result.reason = text;
    return result;
  }
  std::snprintf(text, sizeof(text),
                "the expert acts differently in the edited scene (velocity difference >= %.3f m/s "
                "over %zu consistent phases)",
                smallest, phases.consistent.size());
  result.valid = true;
  result.reason = text;
  return result;
}

}  // namespace contrast
}  // namespace ftncfm
