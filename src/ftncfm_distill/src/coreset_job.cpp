#include "ftncfm_distill/coreset_job.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <torch/cuda.h>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/job_files.h"
#include "ftncfm_core/malloc_tuning.h"
#include "ftncfm_distill/coreset_export.h"
#include "ftncfm_distill/distiller.h"
#include "ftncfm_distill/guide_features.h"
#include "ftncfm_distill/real_data.h"
#include "ftncfm_distill/sample_weights.h"
#include "ftncfm_distill/selection.h"
#include "ftncfm_distill/task_budgets.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm {
namespace distill {
namespace {

constexpr const char* kBagBasename = "coreset";

bool needsWeights(const std::string& method) {
  return method == "ftncfm" || method == "random_weights" || method == "topk";
}

// A file's own problem (not a data set cache, not a results file) as a bad argument.
template <typename Read>
auto readAtStart(const Read& read) {
  try {
    return read();
  } catch (const std::runtime_error& error) {
    throw std::invalid_argument(error.what());
  }
}

// "cpu", "cuda", "cuda:1": refused by name when torch cannot parse it (availability is checked
// where the tasks run, see requireDeviceHere).
void requireDeviceName(const std::string& device) {
  try {
    const at::Device parsed(device);
    (void)parsed;
  } catch (const c10::Error&) {
    throw std::invalid_argument("device '" + device +
                                "' is not a device (expected cpu, cuda or cuda:N)");
  }
}

void requireDeviceHere(const std::string& device) {
  const at::Device parsed(device);
  const bool missing_gpu =
      parsed.has_index() && static_cast<size_t>(parsed.index()) >= torch::cuda::device_count();
  if (parsed.is_cuda() && (!torch::cuda::is_available() || missing_gpu)) {
    throw std::invalid_argument("device '" + device +
                                "' is not available here (LibTorch without CUDA, or no such GPU)");
  }
}

}  // namespace

const std::vector<std::string>& coresetMethods() {
  static const std::vector<std::string> methods = {"ftncfm", "random", "topk", "uniform_ncfm",
                                                   "random_weights"};
  return methods;
}

bool isNcfmMethod(const std::string& method) {
  return method == "ftncfm" || method == "uniform_ncfm" || method == "random_weights";
}

void validate(const CoresetJobSpec& spec, bool weights_file_pending) {
  const auto& methods = coresetMethods();
  if (std::find(methods.begin(), methods.end(), spec.method) == methods.end()) {
    throw std::invalid_argument(
        "unknown method '" + spec.method +
        "' (expected ftncfm, random, topk, uniform_ncfm or random_weights)");
  }
  if (!(spec.params.ratio > 0.0 && spec.params.ratio <= 1.0)) {
    throw std::invalid_argument("ratio must lie in (0, 1], got " +
                                std::to_string(spec.params.ratio));
  }
  if (spec.threads <= 0) throw std::invalid_argument("threads must be positive");
  ftncfm::validate(spec.probabilities);  // before anything is loaded
  if (spec.weight_field != "base_score" && spec.weight_field != "refined_weight") {
    throw std::invalid_argument("unknown weight field '" + spec.weight_field +
                                "' (expected base_score or refined_weight)");
  }
  if (spec.out_dir.empty()) throw std::invalid_argument("output directory is not given");
  // Outputs that cannot be written are refused now, not after the work.
  requireWritableFolder("output directory", spec.out_dir);
  requireInputFile("data set", spec.dataset_path);
  const DatasetCacheInfo data =
      readAtStart([&] { return readDatasetCacheInfo(spec.dataset_path); });
  if (isNcfmMethod(spec.method)) {
    requireInputFile("guide checkpoint", spec.guide_path);
    validate(spec.params);
    requireDeviceName(spec.params.device);
    if (!spec.params.checkpoint_path.empty()) {
      requireWritableFile("checkpoint", spec.params.checkpoint_path);
    }
  } else if (!spec.guide_path.empty()) {
    requireInputFile("guide checkpoint", spec.guide_path);
  }
  if (needsWeights(spec.method) && spec.weights_path.empty()) {
    throw std::invalid_argument("method " + spec.method + " needs a weights file (--weights)");
  }
  if (!spec.weights_path.empty() && !weights_file_pending) {
    requireInputFile("weights file", spec.weights_path);
    const std::string weights_id = readAtStart(
        [&] { return readSampleWeights(spec.weights_path, spec.weight_field).dataset_id; });
    if (weights_id != data.id) {
      throw std::invalid_argument("weights file " + spec.weights_path +
                                  " was computed on data set " + weights_id + ", not on " +
                                  data.id + " (" + spec.dataset_path + ")");
    }
  }
}

std::vector<TaskAssignment> taskAssignments(const RealTaskSet& real,
                                            const std::vector<int64_t>& budgets,
                                            const DistillParams& params) {
  if (budgets.size() != real.tasks.size()) {
    throw std::invalid_argument("taskAssignments: budgets and tasks differ in number");
  }
  std::vector<TaskAssignment> assignments;
  for (size_t k = 0; k < real.tasks.size(); ++k) {
    TaskAssignment a;
    a.task_index = static_cast<uint32_t>(k);
    a.task = real.tasks[k].task;
    a.budget = budgets[k];
    const at::Tensor p = real.tasks[k].probabilities.to(at::kCPU, at::kDouble).contiguous();
    a.probabilities.assign(p.data_ptr<double>(), p.data_ptr<double>() + p.numel());
    a.params = taskParams(params, a.task_index);
    assignments.push_back(std::move(a));
  }
  return assignments;
}

CoresetJobResult runCoresetJob(const CoresetJobSpec& spec, const CoresetJobCallbacks& callbacks) {
  validate(spec);
  // A file-size limit then fails the write that passes it, named, instead of killing the process.
  reportFileSizeLimitAsError();
  const auto stage = [&](const char* name) {
    if (callbacks.stage) callbacks.stage(name);
  };
  const bool local_tasks = !(spec.params.independent_tasks && callbacks.distribute_tasks);
  if (isNcfmMethod(spec.method) && local_tasks) requireDeviceHere(spec.params.device);
  std::error_code created;
  std::filesystem::create_directories(spec.out_dir, created);
  if (created || !std::filesystem::is_directory(spec.out_dir)) {
    throw std::runtime_error("cannot create output directory " + spec.out_dir +
                             (created ? ": " + created.message() : ""));
  }
  stage("load");
  models::setTorchThreads(spec.threads);
  // Large freed tensors stay on the heap: without this the weighted real side ran 2.6x slower.
  tuneMallocForTorch();
  // The guide first: it is small, the data set large, and a bad guide should fail at once.
  std::unique_ptr<models::PolicyModel> model;
  if (!spec.guide_path.empty()) {
    model = std::make_unique<models::PolicyModel>(models::PolicyModel::load(spec.guide_path));
  }
  DatasetCacheInfo info;
  Dataset data = loadDatasetCache(spec.dataset_path, &info);
  // The bag names the state entries; a data set without names cannot be exported.
  if (!data.samples.empty() && data.samples.front().obs.state.size() != data.state_names.size()) {
    throw std::runtime_error("data set " + spec.dataset_path + " has " +
                             std::to_string(data.samples.front().obs.state.size()) +
                             " state entries but " + std::to_string(data.state_names.size()) +
                             " state names; the coreset bag needs one name per entry");
  }
  std::unique_ptr<SampleWeights> weights;
  if (!spec.weights_path.empty()) {
    weights =
        std::make_unique<SampleWeights>(readSampleWeights(spec.weights_path, spec.weight_field));
  }

  RealDataOptions options;
  if (model) {
    options.image_width = model->config().image_width;
    options.image_height = model->config().image_height;
  } else {
    if (data.samples.empty())
      throw std::runtime_error("data set " + spec.dataset_path + " is empty");
    options.image_width = data.samples.front().obs.image.width;
    options.image_height = data.samples.front().obs.image.height;
  }
  options.weights = weights.get();
  options.probabilities = spec.probabilities;
  options.seed = spec.params.seed;
  options.weighting = spec.method == "ftncfm"           ? RealWeighting::kWeights
                      : spec.method == "random_weights" ? RealWeighting::kPermuted
                                                        : RealWeighting::kUniform;
  RealTaskSet real = buildRealTasks(data, options, info.id);
  // NCFM needs only the task tensors from here on: drop the recorded samples (their images are
  // the largest part of the data set).
  if (isNcfmMethod(spec.method)) std::vector<Sample>().swap(data.samples);
  const std::vector<int64_t> budgets = taskBudgets(real.counts(), spec.params.ratio);

  CoresetManifest manifest;
  manifest.method = spec.method;
  manifest.ratio = spec.params.ratio;
  manifest.seed = spec.params.seed;
  manifest.dataset_path = spec.dataset_path;
  manifest.dataset_id = info.id;
  manifest.model_path = spec.guide_path;
  manifest.model_id = spec.guide_path.empty() ? "" : fileChecksum(spec.guide_path);
  manifest.weights_path = spec.weights_path;
  manifest.weight_field = weights ? spec.weight_field : "";
  manifest.gamma = weights ? spec.probabilities.gamma : 0.0;
  manifest.probability_mapping = weights ? toString(spec.probabilities.mapping) : "";
  manifest.temperature = weights ? spec.probabilities.temperature : 0.0;
  for (const auto& task : real.tasks) {
    manifest.tasks.push_back(task.task);
    manifest.real_samples += task.size();
  }
  manifest.budgets = budgets;

  Coreset coreset;
  CoresetJobResult result;
  if (isNcfmMethod(spec.method)) {
    if (model->config().state_dim != static_cast<int>(data.state_names.size()) &&
        !data.state_names.empty()) {
      throw std::runtime_error("guide '" + spec.guide_path + "' was made for " +
                               std::to_string(model->config().state_dim) +
                               " state dimensions, data set '" + spec.dataset_path + "' has " +
                               std::to_string(data.state_names.size()));
    }
    std::vector<DistilledTask> distilled_tasks;
    std::unique_ptr<GuideFeatures> network;
    // The frozen feature network and the real features, where the tasks run in this process.
    const auto prepareNetwork = [&] {
      std::vector<std::string> instructions;
      for (const auto& task : real.tasks) instructions.push_back(task.instruction);
      network =
          std::make_unique<GuideFeatures>(std::move(*model), instructions, spec.params.device);
      model.reset();
      stage("features");
      computeRealFeatures(real, *network, spec.params.feature_chunk);
    };
    if (spec.params.independent_tasks) {
      const std::vector<TaskAssignment> assignments = taskAssignments(real, budgets, spec.params);
      std::vector<TaskCoreset> done;
      if (callbacks.distribute_tasks) {
        model.reset();
        stage("distill");
        done = callbacks.distribute_tasks(assignments);
        if (done.size() != assignments.size()) {
          throw std::runtime_error("distributed distillation returned " +
                                   std::to_string(done.size()) + " tasks for " +
                                   std::to_string(assignments.size()));
        }
      } else {
        prepareNetwork();
        stage("distill");
        int64_t offset = 0;
        const int64_t total = spec.params.max_iterations * static_cast<int64_t>(assignments.size());
        for (const TaskAssignment& assignment : assignments) {
          TaskCallbacks task_callbacks;
          task_callbacks.cancelled = callbacks.cancelled;
          if (callbacks.iteration) {
            task_callbacks.iteration = [&](int64_t iterations, int64_t, double loss) {
              CoresetIteration it;
              it.iteration = offset + iterations;
              it.max_iterations = total;
              it.loss = loss;
              callbacks.iteration(it);
            };
          }
          done.push_back(distillTask(*network, real, assignment, task_callbacks));
          // A task that stopped early by its plateau rule gives its remaining iterations up.
          offset += assignment.params.max_iterations;
        }
      }
      bool all_plateaued = true;
      double loss_sum = 0.0;
      for (size_t k = 0; k < done.size(); ++k) {
        distilled_tasks.push_back(toDistilledTask(done[k], real.tasks[k]));
        all_plateaued = all_plateaued && done[k].status == toString(DistillStatus::kPlateau);
        manifest.iterations += done[k].iterations;
        loss_sum += done[k].final_loss;
      }
      manifest.status =
          toString(all_plateaued ? DistillStatus::kPlateau : DistillStatus::kIterationCap);
      manifest.final_loss = done.empty() ? 0.0 : loss_sum / static_cast<double>(done.size());
    } else {
      prepareNetwork();
      stage("distill");
      DistillCallbacks distill_callbacks;
      if (callbacks.iteration) {
        distill_callbacks.progress = [&](const DistillProgress& p) {
          CoresetIteration it;
          it.iteration = p.iteration;
          it.max_iterations = p.max_iterations;
          it.loss = p.loss;
          it.frequency_norm_mean = p.frequency_norm_mean;
          it.frequency_norm_std = p.frequency_norm_std;
          it.synthetic_lr = p.synthetic_lr;
          it.psi_lr = p.psi_lr;
          it.eta_seconds = p.eta_seconds;
          callbacks.iteration(it);
        };
      }
      distill_callbacks.cancelled = callbacks.cancelled;
      DistillResult distilled = distill(*network, real.tasks, spec.params, distill_callbacks);
      if (distilled.status == DistillStatus::kCancelled) {
        throw std::runtime_error("distillation cancelled after " +
                                 std::to_string(distilled.iterations) +
                                 " iterations; no coreset written");
      }
      distilled_tasks = std::move(distilled.tasks);
      manifest.status = toString(distilled.status);
      manifest.iterations = distilled.iterations;
      manifest.final_loss = distilled.final_loss;
    }
    coreset = coresetFromDistilled(distilled_tasks, real, kBagBasename);
    manifest.params_json = paramsJson(spec.params);
  } else {
    std::vector<std::vector<int64_t>> rows;
    if (spec.method == "random") {
      rows = selectRandom(real.counts(), budgets, spec.params.seed);
    } else {
      rows = selectTopK(real.weights, budgets);
    }
    coreset = coresetFromSelection(data, real, rows, kBagBasename);
    manifest.status = "selection";
  }
  stage("export");
  exportCoreset(spec.out_dir, kBagBasename, coreset, data.state_names, manifest);
  result.bag_path = spec.out_dir + "/" + kBagBasename + ".bag";
  result.manifest_path = spec.out_dir + "/manifest.json";
  result.samples = static_cast<int64_t>(coreset.samples.size());
  result.budgets = budgets;
  result.status = manifest.status;
  result.iterations = manifest.iterations;
  result.final_loss = manifest.final_loss;
  return result;
}

}  // namespace distill
}  // namespace ftncfm
