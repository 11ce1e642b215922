// One coreset from files to files, for the command-line tool (and the node to come): a data set
// cache, a guide checkpoint and optionally a stage-1 weights file in; <out>/coreset.bag and
// <out>/manifest.json out. Five methods (issue 12), all at the same per-task budgets
// (taskBudgets over the training split):
//   ftncfm          NCFM with p from the weights (samplingProbabilities per task)
//   uniform_ncfm    NCFM with uniform p
//   random_weights  NCFM with the weights' p permuted within each task (seeded)
//   random          a seeded random subset of real training samples
//   topk            the real training samples with the highest Score_base per task
// Torch-free interface.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ftncfm_core/sampling_probabilities.h"
#include "ftncfm_distill/distill_params.h"
#include "ftncfm_distill/task_distillation.h"

namespace ftncfm {
namespace distill {

struct RealTaskSet;

struct CoresetJobSpec {
  std::string dataset_path;  // data set cache (required)
  std::string guide_path;    // guide checkpoint (required by the NCFM methods)
  std::string weights_path;  // influence results (required by ftncfm, random_weights, topk)
  std::string weight_field = "base_score";
  ProbabilityMappingParams probabilities;  // weights to p: mapping, floor gamma, temperature
  std::string method = "ftncfm";
  std::string out_dir;  // required
  int threads = 1;
  DistillParams params;  // ratio, seed, max_iterations, ... (NCFM); ratio and seed for all
};

const std::vector<std::string>& coresetMethods();
bool isNcfmMethod(const std::string& method);

// Every check that needs no heavy work (method, ratio, sizes, files present, weights present when
// the method needs them); throws std::invalid_argument with the reason. weights_file_pending: the
// weights file is named but written later (distill_node's copy of the records topic), so only
// its existence is not checked.
void validate(const CoresetJobSpec& spec, bool weights_file_pending = false);

struct CoresetJobResult {
  std::string bag_path;
  std::string manifest_path;
  int64_t samples = 0;
  std::vector<int64_t> budgets;
  std::string status;  // iteration_cap, plateau or selection
  int64_t iterations = 0;
  double final_loss = 0.0;
};

// One NCFM iteration as the job reports it (the Torch-free part of DistillProgress).
struct CoresetIteration {
  int64_t iteration = 0;  // iterations done
  int64_t max_iterations = 0;
  double loss = 0.0;                 // mean over tasks
  double frequency_norm_mean = 0.0;  // psi's frequencies: mean and std of ||t_k||
  double frequency_norm_std = 0.0;
  double synthetic_lr = 0.0;
  double psi_lr = 0.0;
  double eta_seconds = -1.0;  // < 0: unknown
};

struct CoresetJobCallbacks {
  std::function<void(const std::string& stage)> stage;  // "load", "features", "distill", "export"
  std::function<void(const CoresetIteration&)> iteration;  // after every NCFM iteration
  std::function<bool()> cancelled;  // NCFM only; a cancelled run exports nothing
  // independent_tasks only: distills the tasks elsewhere (distill_node hands them to distill
  // workers) and returns one TaskCoreset per assignment, in order; throws to abort (nothing is
  // exported then). Unset: the tasks run one after another in this process.
  std::function<std::vector<TaskCoreset>(const std::vector<TaskAssignment>&)> distribute_tasks;
};

// The assignments of an independent-tasks run (one per task, in task order): each task's p as
// the method made it, its budget and taskParams. The job's inputs to distribute_tasks.
std::vector<TaskAssignment> taskAssignments(const RealTaskSet& real,
                                            const std::vector<int64_t>& budgets,
                                            const DistillParams& params);

// validate(spec), then the work. Throws std::runtime_error on unreadable inputs and on a cancelled
// run (nothing is exported then).
CoresetJobResult runCoresetJob(const CoresetJobSpec& spec,
                               const CoresetJobCallbacks& callbacks = {});

}  // namespace distill
}  // namespace ftncfm
