// The minmax loop of influence-weighted NCFM (docs/algorithm.md, Stage 3): per iteration one
// descent step on the synthetic tensors (AdamW) and one ascent step on the sampling network psi
// (SGD with momentum), each with its own schedule; a plateau rule or the iteration cap stops it;
// checkpoints resume it bit-exactly; progress and cancel let a node wrap it.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_distill/distill_params.h"
#include "ftncfm_distill/feature_network.h"
#include "ftncfm_distill/real_task_data.h"
#include "ftncfm_distill/sampling_network.h"
#include "ftncfm_distill/synthetic_set.h"

namespace ftncfm {
namespace distill {

struct DistillProgress {
  int64_t iteration = 0;  // iterations done (1 after the first)
  int64_t max_iterations = 0;
  double loss = 0.0;                 // the loss of the iteration just done (mean over tasks)
  std::vector<double> task_losses;   // per task (in the order of the RealTaskData)
  double frequency_norm_mean = 0.0;  // psi's output: mean and std of ||t_k|| over the K frequencies
  double frequency_norm_std = 0.0;
  double synthetic_lr = 0.0;  // the scheduled rates of the iteration just done
  double psi_lr = 0.0;
  double eta_seconds = -1.0;     // remaining time to the cap at this process's pace; < 0 = unknown
  double elapsed_seconds = 0.0;  // this process's time in run()
};

struct DistillCallbacks {
  std::function<void(const DistillProgress&)> progress;  // after every iteration
  // Polled before every iteration and between real-feature chunks; true stops the run after
  // writing a checkpoint of the last whole iteration (the tensors' state is then that iteration's).
  std::function<bool()> cancelled;
};

enum class DistillStatus { kIterationCap, kPlateau, kCancelled };
std::string toString(DistillStatus status);

// One task's outcome: the synthetic tensors (detached copies) and, for each synthetic sample, the
// nearest real training sample of the task in normalized feature space.
struct DistilledTask {
  SyntheticTask synthetic;
  std::vector<int64_t> nearest_rows;      // rows into the task's RealTaskData
  std::vector<std::string> nearest_ids;   // their sample ids
  std::vector<double> nearest_distances;  // Euclidean, between L2-normalized features
};

struct DistillResult {
  DistillStatus status = DistillStatus::kIterationCap;
  int64_t iterations = 0;            // iterations done in all, across resumes
  double final_loss = 0.0;           // loss of the last iteration (0 before any)
  bool resumed = false;              // the run started from a checkpoint
  std::vector<DistilledTask> tasks;  // empty nearest_* when cancelled (no coreset then)
};

class Distiller {
 public:
  // Validates params and data, freezes the network's parameters (requires_grad false), sizes the
  // per-task budgets (taskBudgets) and initializes the synthetic set and psi from params.seed.
  // The network must outlive the Distiller. Real features are computed on the first step or run.
  // budgets: one per task to use instead of taskBudgets over these tasks (an independently
  // distilled task keeps the budget it has in the whole set).
  Distiller(FeatureNetwork& network, std::vector<RealTaskData> tasks, DistillParams params,
            std::vector<int64_t> budgets = {});
  ~Distiller();
  Distiller(const Distiller&) = delete;
  Distiller& operator=(const Distiller&) = delete;

  // Runs until the cap, the plateau rule or cancel. Resumes first from params.checkpoint_path when
  // params.resume and the file exists and no step was taken yet. Writes checkpoints every
  // checkpoint_every iterations, at the end and on cancel (when checkpoint_path is set).
  DistillResult run(const DistillCallbacks& callbacks = {});

  // One iteration (computes the real features first when needed); returns its loss.
  double step();

  // The state as a checkpoint at path (atomic), and back. load throws when the checkpoint was
  // written with other trajectory parameters (trajectoryJson) or other real data (ids, p, shapes).
  void saveCheckpoint(const std::string& path) const;
  void loadCheckpoint(const std::string& path);

  int64_t iteration() const;  // iterations done
  bool plateaued() const;     // the plateau rule said stop
  const std::vector<int64_t>& budgets() const;
  const std::vector<SyntheticTask>& synthetic() const;  // the live (learnable) tensors
  SamplingNetwork& psi();
  const DistillParams& params() const;
  // Normalized real features of task k [N_k, D] (computes them when needed).
  const at::Tensor& realFeatures(size_t task);
  // Detached copies of the synthetic tensors plus nearest real samples (no cancel, no step).
  std::vector<DistilledTask> distilledTasks();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Distiller(network, tasks, params).run(callbacks).
DistillResult distill(FeatureNetwork& network, std::vector<RealTaskData> tasks,
                      const DistillParams& params, const DistillCallbacks& callbacks = {});

}  // namespace distill
}  // namespace ftncfm
