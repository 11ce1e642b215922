// Training the policy (and the guide model, the same architecture on a smaller budget) with the
// The optimizer and convergence rule of docs/algorithm.md; resumable bit for bit from periodic
// training states.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/progress.h"
#include "ftncfm_models/model_config.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::models {

constexpr uint32_t kTrainingStateVersion = 1;

struct TrainingConfig {
  ModelConfig model;
  uint64_t seed = 1;  // initial weights, data order, augmentation
  int threads = 1;    // torch::set_num_threads
  // AdamW on all parameters (docs/algorithm.md defaults); constant learning rate.
  double learning_rate = 1e-4;
  double weight_decay = 1e-2;
  int batch_size = 256;  // the training set size when that is smaller
  // Convergence rule: every eval_every steps the validation loss is measured; training stops
  // when it has not fallen at least min_relative_improvement below the last reference value
  // (the last loss that did) for `patience` evaluations in a row, or at max_steps.
  int64_t eval_every = 100;
  int patience = 10;
  double min_relative_improvement = 0.01;
  int64_t max_steps = 20000;
  // Learning-rate decay at the end of training (docs/models.md): up to lr_decays times, when the
  // convergence rule fires the learning rate is multiplied by lr_decay_factor and training goes
  // on under the same rule instead of stopping; the first decay happens at the latest at step
  // lr_decay_latest_step (0: only at a plateau), so a run near the cap still gets one.
  // lr_decays = 0 is a constant learning rate.
  int lr_decays = 0;
  double lr_decay_factor = 0.1;
  int64_t lr_decay_latest_step = 0;
  // Called with the weights just before each decay (decay 1, 2, ...): the policy of the same
  // run without that decay, for comparing the two from one training.
  std::function<void(const PolicyModel& model, int64_t step, int decay)> before_lr_decay;
  // Budget mode: > 0 trains exactly this many steps (validation still measured and reported).
  int64_t budget_steps = 0;
  // Augmentation: each training image is shifted by up to this many pixels in x and y (edge
  // pixels repeated); 0 = off.
  int augment_shift_pixels = 0;
  // Early stopping's classical form: the weights of the evaluation with the lowest validation
  // loss replace the last ones at the end (a small training set overfits long before the
  // convergence rule stops it). Training itself, and its length, are unchanged.
  bool restore_best = false;
  int64_t log_every = 50;  // steps between progress reports
  // Calls tuneMallocForTorch() (process-wide, see malloc_tuning.h): 2-2.5x faster steps here.
  bool tune_malloc = true;
  bool print_progress = true;
  // A training state (model, AdamW, random and data-order state) is written here every
  // checkpoint_every steps (0: only at the end) when the path is not empty.
  std::string checkpoint_path;
  int64_t checkpoint_every = 0;
  std::string resume_from;  // a training state to continue from (exactly)

  void validate() const;  // throws std::invalid_argument naming the field
};

struct TrainingProgress {
  int64_t step = 0;
  int64_t total_steps = 0;                                       // budget_steps, else max_steps
  double train_loss = std::numeric_limits<double>::quiet_NaN();  // mean since the last report
  double val_loss = std::numeric_limits<double>::quiet_NaN();    // NaN unless evaluated now
  double learning_rate = 0.0;
  double samples_per_second = 0.0;  // training steps only, since the last report
  double elapsed_seconds = 0.0;
};

// Called every log_every steps and after every evaluation.
using TrainingCallback = std::function<void(const TrainingProgress&)>;

// What to train on; validation may come from another data set (a coreset is validated on the
// real data's held-out episodes).
struct TrainingSet {
  const Dataset* train_data = nullptr;
  std::vector<size_t> train_indices;
  const Dataset* validation_data = nullptr;  // null or no indices: no validation, no convergence
  std::vector<size_t> validation_indices;
  // Optional loss weight per train_indices entry (finite, > 0), e.g. importance weights 1 / (n p)
  // of a p-drawn coreset; empty: every sample weighs the same. Validation stays unweighted.
  std::vector<double> train_weights;

  static TrainingSet split(const Dataset& data);  // data.train_indices / validation_indices
  static TrainingSet all(const Dataset& train, const Dataset* validation = nullptr);
};

struct TrainingResult {
  PolicyModel model;  // the final weights (restore_best: the best evaluation's)
  int64_t steps = 0;
  double seconds = 0.0;     // wall time of this and all resumed-from runs together
  std::string stop_reason;  // "converged", "step_cap" or "budget"
  double best_val_loss = std::numeric_limits<double>::quiet_NaN();
  std::vector<int64_t> lr_decay_steps;  // the step of each learning-rate decay
  double final_val_loss = std::numeric_limits<double>::quiet_NaN();  // the last evaluation's
  std::vector<TrainingProgress> evaluations;
  // restore_best: the step whose weights `model` holds (the best evaluation); 0: the last ones.
  int64_t restored_step = 0;
};

// Throws Cancelled when `cancel` is set, after writing the training state of the last whole step
// to checkpoint_path (when set; atomically, nothing half-written), so resume_from continues
// exactly.
TrainingResult train(const TrainingSet& set, const TrainingConfig& config,
                     const TrainingCallback& callback = {}, const CancelToken* cancel = nullptr);
TrainingResult train(const Dataset& data, const TrainingConfig& config,
                     const TrainingCallback& callback = {}, const CancelToken* cancel = nullptr);

// The weight of every train_indices sample from a JSON object {"bag/episode/step": weight, ...}
// (ftncfm_train --sample-weights): throws std::invalid_argument naming the file and the first id
// whose weight is missing, not a number, not finite or not > 0. Ids of other samples are ignored.
std::vector<double> sampleWeightsFromFile(const std::string& path, const Dataset& data,
                                          const std::vector<size_t>& indices);

// The guide model's budget: `fraction` of the standard (full-data) budget, at least one step.
int64_t guideBudgetSteps(int64_t standard_steps, double fraction = 0.10);

}  // namespace ftncfm::models
