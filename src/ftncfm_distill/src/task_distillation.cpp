#include "ftncfm_distill/task_distillation.h"

#include <ATen/ATen.h>

#include <stdexcept>
#include <utility>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/malloc_tuning.h"
#include "ftncfm_distill/distiller.h"
#include "ftncfm_distill/guide_features.h"
#include "ftncfm_distill/real_data.h"
#include "ftncfm_distill/seed_stream.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm {
namespace distill {
namespace {

std::vector<float> flatFloats(const at::Tensor& tensor, std::vector<int64_t>* shape) {
  const at::Tensor cpu = tensor.detach().to(at::kCPU, at::kFloat).contiguous();
  *shape = cpu.sizes().vec();
  const float* data = cpu.data_ptr<float>();
  return std::vector<float>(data, data + cpu.numel());
}

at::Tensor tensorOf(const std::vector<float>& values, const std::vector<int64_t>& shape,
                    const std::string& what) {
  int64_t count = 1;
  for (int64_t size : shape) count *= size;
  if (shape.empty() || count != static_cast<int64_t>(values.size())) {
    throw std::invalid_argument("task coreset: " + what + " has " + std::to_string(values.size()) +
                                " values for its shape");
  }
  return at::tensor(at::ArrayRef<float>(values), at::kFloat).reshape(shape);
}

}  // namespace

DistillParams taskParams(const DistillParams& run, uint32_t task_index) {
  DistillParams params = run;
  params.seed = deriveSeed(run.seed, SeedStream::kTask, task_index);
  if (!run.checkpoint_path.empty()) {
    params.checkpoint_path = run.checkpoint_path + ".task" + std::to_string(task_index);
  }
  return params;
}

TaskCoreset distillTask(GuideFeatures& network, RealTaskSet& set, const TaskAssignment& assignment,
                        const TaskCallbacks& callbacks) {
  const size_t k = assignment.task_index;
  if (k >= set.tasks.size() || set.tasks[k].task != assignment.task) {
    throw std::invalid_argument("task " + std::to_string(k) + " '" + assignment.task +
                                "' is not in the data set's task order");
  }
  RealTaskData task = set.tasks[k];
  if (static_cast<int64_t>(assignment.probabilities.size()) != task.size()) {
    throw std::invalid_argument(
        "task '" + assignment.task + "': " + std::to_string(assignment.probabilities.size()) +
        " probabilities for " + std::to_string(task.size()) + " training samples");
  }
  // The set's p are float32 (buildRealTasks); the assignment carries the same values exactly.
  task.probabilities =
      at::tensor(at::ArrayRef<double>(assignment.probabilities), at::kDouble).to(at::kFloat);
  if (!task.features.defined()) {
    computeTaskFeatures(set, k, network, assignment.params.feature_chunk);
    task.features = set.tasks[k].features;
  }
  Distiller distiller(network, {task}, assignment.params, {assignment.budget});
  DistillCallbacks distill_callbacks;
  distill_callbacks.cancelled = callbacks.cancelled;
  if (callbacks.iteration) {
    distill_callbacks.progress = [&](const DistillProgress& p) {
      callbacks.iteration(p.iteration, p.max_iterations, p.loss);
    };
  }
  const DistillResult result = distiller.run(distill_callbacks);
  if (result.status == DistillStatus::kCancelled) {
    throw std::runtime_error("distillation of task '" + assignment.task + "' cancelled after " +
                             std::to_string(result.iterations) + " iterations");
  }
  const DistilledTask& distilled = result.tasks.at(0);
  TaskCoreset out;
  out.task_index = assignment.task_index;
  out.task = assignment.task;
  out.images = flatFloats(distilled.synthetic.images, &out.image_shape);
  out.states = flatFloats(distilled.synthetic.states, &out.state_shape);
  out.actions = flatFloats(distilled.synthetic.actions, &out.action_shape);
  out.init_rows = distilled.synthetic.init_rows;
  out.nearest_rows = distilled.nearest_rows;
  out.nearest_distances = distilled.nearest_distances;
  out.status = toString(result.status);
  out.iterations = result.iterations;
  out.final_loss = result.final_loss;
  return out;
}

DistilledTask toDistilledTask(const TaskCoreset& coreset, const RealTaskData& real) {
  DistilledTask task;
  SyntheticTask& s = task.synthetic;
  s.task_index = coreset.task_index;
  s.task = real.task;
  s.instruction = real.instruction;
  s.images = tensorOf(coreset.images, coreset.image_shape, "images");
  s.states = tensorOf(coreset.states, coreset.state_shape, "states");
  s.actions = tensorOf(coreset.actions, coreset.action_shape, "actions");
  s.init_rows = coreset.init_rows;
  const int64_t m = s.images.size(0);
  if (s.states.size(0) != m || s.actions.size(0) != m ||
      static_cast<int64_t>(coreset.nearest_rows.size()) != m ||
      coreset.nearest_distances.size() != coreset.nearest_rows.size()) {
    throw std::invalid_argument("task coreset '" + coreset.task + "': sample counts disagree");
  }
  task.nearest_rows = coreset.nearest_rows;
  task.nearest_distances = coreset.nearest_distances;
  for (int64_t row : coreset.nearest_rows) {
    if (row < 0 || row >= real.size()) {
      throw std::invalid_argument("task coreset '" + coreset.task + "': nearest row " +
                                  std::to_string(row) + " outside the task's samples");
    }
    task.nearest_ids.push_back(real.ids[static_cast<size_t>(row)]);
  }
  return task;
}

struct TaskDistiller::Impl {
  RealTaskSet set;
  std::unique_ptr<GuideFeatures> network;
};

TaskDistiller::TaskDistiller(const std::string& dataset_path, const std::string& guide_path,
                             const std::string& device)
    : impl_(std::make_unique<Impl>()) {
  tuneMallocForTorch();  // as the coreset job does (large freed tensors stay on the heap)
  models::PolicyModel model = models::PolicyModel::load(guide_path);
  DatasetCacheInfo info;
  Dataset data = loadDatasetCache(dataset_path, &info);
  RealDataOptions options;  // uniform p: every assignment brings its own
  options.image_width = model.config().image_width;
  options.image_height = model.config().image_height;
  impl_->set = buildRealTasks(data, options, info.id);
  std::vector<Sample>().swap(data.samples);
  std::vector<std::string> instructions;
  for (const RealTaskData& task : impl_->set.tasks) instructions.push_back(task.instruction);
  impl_->network = std::make_unique<GuideFeatures>(std::move(model), instructions, device);
}

TaskDistiller::~TaskDistiller() = default;

TaskCoreset TaskDistiller::distill(const TaskAssignment& assignment,
                                   const TaskCallbacks& callbacks) {
  return distillTask(*impl_->network, impl_->set, assignment, callbacks);
}

}  // namespace distill
}  // namespace ftncfm
