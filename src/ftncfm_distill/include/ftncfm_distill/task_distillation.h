// One task of an independent-tasks distillation (DistillParams::independent_tasks) as a unit of
// work that gives the same result bit for bit in the coreset job's own process and on a distill
// worker on another machine: what it needs (TaskAssignment: the files, the task's sampling
// probabilities, its budget in the whole set and its own parameters) and what comes back
// (TaskCoreset: the synthetic tensors as plain floats and the nearest real rows). Torch-free, so
// the ROS nodes and the service messages handle it without LibTorch headers.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_distill/distill_params.h"

namespace ftncfm {
namespace distill {

class GuideFeatures;
struct RealTaskSet;
struct RealTaskData;
struct DistilledTask;

struct TaskAssignment {
  uint32_t task_index = 0;  // position of the task in the data set's task order (by name)
  std::string task;         // its name, checked against the data set
  int64_t budget = 0;       // synthetic samples (taskBudgets over the whole set)
  // p per training row of the task, in data set order (already the method's: from the weights,
  // permuted or uniform).
  std::vector<double> probabilities;
  DistillParams params;  // the task's own (taskParams of the run's)
};

struct TaskCoreset {
  uint32_t task_index = 0;
  std::string task;
  // Row-major float32 copies of the synthetic tensors and their shapes ([M, 3, H, W], [M, S],
  // [M, A]).
  std::vector<int64_t> image_shape, state_shape, action_shape;
  std::vector<float> images, states, actions;
  std::vector<int64_t> init_rows;         // real row each sample started from (real_by_p init)
  std::vector<int64_t> nearest_rows;      // rows into the task's training samples
  std::vector<double> nearest_distances;  // Euclidean, between L2-normalized features
  std::string status;                     // iteration_cap or plateau
  int64_t iterations = 0;
  double final_loss = 0.0;
};

// The parameters task k runs with: the run's, with seed deriveSeed(seed, kTask, k) and the
// checkpoint "<checkpoint_path>.task<k>" (none when the run has none).
DistillParams taskParams(const DistillParams& run, uint32_t task_index);

struct TaskCallbacks {
  // After every iteration of the task: iterations done, the cap, the iteration's loss.
  std::function<void(int64_t done, int64_t max_iterations, double loss)> iteration;
  std::function<bool()> cancelled;  // true stops after a checkpoint; distillTask then throws
};

// Distills task `task_index` of `set` (features computed when the set has none for it) with
// `probabilities` replacing the set's, on `network`. Throws std::runtime_error when cancelled.
TaskCoreset distillTask(GuideFeatures& network, RealTaskSet& set, const TaskAssignment& assignment,
                        const TaskCallbacks& callbacks = {});

// The TaskCoreset as the export takes it (tensors, nearest ids from the set's rows).
DistilledTask toDistilledTask(const TaskCoreset& coreset, const RealTaskData& real);

// A distill worker's side: the data set (training split, uniform p) and the guide loaded once,
// then any number of assignments on them. Throws on unreadable files.
class TaskDistiller {
 public:
  TaskDistiller(const std::string& dataset_path, const std::string& guide_path,
                const std::string& device = "cpu");
  ~TaskDistiller();
  TaskDistiller(const TaskDistiller&) = delete;
  TaskDistiller& operator=(const TaskDistiller&) = delete;

  TaskCoreset distill(const TaskAssignment& assignment, const TaskCallbacks& callbacks = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace distill
}  // namespace ftncfm
