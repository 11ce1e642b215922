#include "ftncfm_sim/demo_recorder.h"

#include <filesystem>
#include <stdexcept>

#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/seeded_random.h"
#include "ftncfm_sim/sim_env.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace sim {
namespace {

RecordedStep snapshot(SimEnv& env, Image image, const std::vector<float>& action) {
  RecordedStep step;
  step.time = env.simTime();
  step.image = std::move(image);
  step.joint_names = env.jointNames();
  step.joint_positions = env.jointPositions();
  step.joint_velocities = env.jointVelocities();
  step.end_effector = env.endEffectorPose();
  for (const auto& [name, pose] : env.objectPoses()) step.objects.emplace_back(name, pose);
  step.action = action;
  return step;
}

}  // namespace

std::string demoBagName(const std::string& task, uint64_t seed) {
  return task + "_s" + std::to_string(seed) + ".bag";
}

DemoRecorder::DemoRecorder(const DemoRecorderParams& params) : params_(params) {
  if (params.render.backend == "none") {
    throw std::invalid_argument("the demo recorder needs a rendering back-end, not 'none'");
  }
  if (!(params.action_noise >= 0.0)) throw std::invalid_argument("action_noise must be >= 0");
  if (params.max_attempts_factor == 0) {
    throw std::invalid_argument("max_attempts_factor must be at least 1");
  }
}

bool DemoRecorder::recordEpisode(const std::string& task, uint64_t seed, const std::string& path,
                                 const CancelToken& cancel,
                                 const std::function<void(const Image&)>& on_frame) const {
  const SceneSpec spec = makeScene(task, seed);
  SimEnv env(spec, params_.render);
  ExpertPolicy expert(&env);
  expert.reset(spec.instruction);

  BagEpisodeWriter writer(path, params_.bag);
  EpisodeHeader header;
  header.index = 0;
  header.task = task;
  header.instruction = spec.instruction;
  header.scene_spec_json = spec.toJson();
  header.camera = env.cameraIntrinsics();
  writer.beginEpisode(header);
  // Each step records the observation and the action taken from it; the episode ends at success
  // (after recording the final, successful observation with a zero action) or at the cap.
  bool success = false;
  SeededRandom noise(seed, "demo action noise");
  for (int t = 0; t <= env.maxSteps(); ++t) {
    cancel.throwIfCancelled();
    Observation obs = env.observe();
    if (on_frame) on_frame(obs.image);
    success = env.success();
    const bool last = success || t == env.maxSteps();
    const std::vector<float> action =
        last ? std::vector<float>(kActionSize, 0.f) : expert.act(obs);
    writer.writeStep(snapshot(env, std::move(obs.image), action));
    if (last) break;
    std::vector<float> executed = action;
    if (params_.action_noise > 0.0) {
      for (int i = 0; i < 3; ++i)
        executed[i] += static_cast<float>(params_.action_noise * noise.normal());
    }
    env.step(executed);
  }
  writer.endEpisode(success);
  if (success) writer.close();
  return success;  // a failed episode's writer removes its partial bag
}

RecordOutcome DemoRecorder::record(const RecordRequest& request, const ProgressSink& progress,
                                   const CancelToken& cancel,
                                   const std::function<void(const Image&)>& on_frame) const {
  const std::vector<std::string> tasks = request.tasks.empty() ? taskNames() : request.tasks;
  for (const auto& task : tasks) findTask(task);  // throws on an unknown task, before any work
  if (request.episodes_per_task == 0) throw std::invalid_argument("episodes_per_task must be > 0");
  if (request.output_dir.empty()) throw std::invalid_argument("output_dir is empty");
  if (request.seed + uint64_t{request.episodes_per_task} * params_.max_attempts_factor >
      kDemoSeedLimit) {
    throw std::invalid_argument("demonstration seeds must stay below " +
                                std::to_string(kDemoSeedLimit) + " (evaluation seeds)");
  }
  std::filesystem::create_directories(request.output_dir);

  RecordOutcome outcome;
  Progress p;
  p.stage = "record";
  p.total = tasks.size() * request.episodes_per_task;
  EtaEstimator eta;
  for (const auto& task : tasks) {
    uint32_t recorded = 0;
    const uint64_t attempts = uint64_t{request.episodes_per_task} * params_.max_attempts_factor;
    for (uint64_t k = 0; k < attempts && recorded < request.episodes_per_task; ++k) {
      const uint64_t seed = request.seed + k;
      const std::string path =
          (std::filesystem::path(request.output_dir) / demoBagName(task, seed)).string();
      if (recordEpisode(task, seed, path, cancel, on_frame)) {
        outcome.bags.push_back(path);
        ++recorded;
        ++outcome.episodes_recorded;
        ++p.done;
        p.eta_seconds = eta.etaSeconds(p.done, p.total);
        if (progress) progress(p);
      } else {
        ++outcome.expert_failures;
      }
    }
    if (recorded < request.episodes_per_task) {
      throw std::runtime_error("task " + task + ": the expert succeeded on only " +
                               std::to_string(recorded) + " of " + std::to_string(attempts) +
                               " seeds from " + std::to_string(request.seed));
    }
  }
  return outcome;
}

}  // namespace sim
}  // namespace ftncfm
