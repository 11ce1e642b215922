// A guide model and its data set loaded for Stage 1: s_val per task by LiSSA and batched
// Score_base of samples along a given s_val. Torch-free interface (the tensors stay inside), so the
// job and the nodes compile without LibTorch headers. Used by the coordinator (s_val, and scoring
// without workers) and by every worker (scoring its shards).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_influence/lissa_params.h"
#include "ftncfm_influence/scoring_options.h"

namespace ftncfm::influence {

// s_val of one task with the LiSSA diagnostics.
struct TaskSolution {
  std::string task;
  std::vector<float> s_val;  // flat, parameter registration order; the model's dtype (float32)
  size_t validation_samples = 0;
  size_t scored_samples = 0;
  double scale = 0.0;
  double damping = 0.0;
  double effective_damping = 0.0;
  double lambda_max = 0.0;
  double final_residual = 0.0;  // ||h_J - h_{J-1}|| of the last repeat
  double seconds = 0.0;
};

class InfluenceEngine {
 public:
  // Loads and verifies both files; throws std::runtime_error naming the file and the problem.
  InfluenceEngine(const std::string& dataset_path, const std::string& model_path);
  ~InfluenceEngine();
  InfluenceEngine(const InfluenceEngine&) = delete;
  InfluenceEngine& operator=(const InfluenceEngine&) = delete;

  const Dataset& dataset() const;
  const std::string& datasetId() const;  // the cache's id (payload checksum)
  size_t parameterCount() const;

  // s_val = (H + d s I)^-1 g_val, H the Hessian of the training objective (all training samples),
  // g_val the mean loss gradient of `validation` (data set indices).
  TaskSolution solveTask(const std::string& task, const std::vector<size_t>& validation,
                         const LissaParams& settings, uint64_t seed) const;

  // Every task's s_val at once (lissaInverseHvps): one scale estimate, one minibatch per step for
  // all tasks. Solution t is bitwise equal to solveTask(tasks[t].task, tasks[t].validation,
  // settings, seed) but for `seconds` (the whole call's, the same in every solution).
  struct TaskValidation {
    std::string task;
    std::vector<size_t> validation;  // data set indices
  };
  std::vector<TaskSolution> solveTasks(const std::vector<TaskValidation>& tasks,
                                       const LissaParams& settings, uint64_t seed) const;

  // Called after every chunk with (chunks done, chunks total); may throw to stop (cancel).
  using ChunkCallback = std::function<void(size_t, size_t)>;
  // Score_base = g_i^T s_val for `samples` (data set indices), in chunks of chunk_size positions
  // of this list. A list that is one shard of a longer list cut on the chunk grid gets
  // bit-identical scores to the longer list.
  std::vector<double> score(const std::vector<uint32_t>& samples, const std::vector<float>& s_val,
                            uint32_t chunk_size, const ChunkCallback& after_chunk = {}) const;
  // The same by options.method (ScoringMethod::kExact: the call above).
  std::vector<double> score(const std::vector<uint32_t>& samples, const std::vector<float>& s_val,
                            const ScoringOptions& options,
                            const ChunkCallback& after_chunk = {}) const;

  // Stage 2: g_test, the flat mean loss gradient over `samples` (data set indices; a task's
  // validation samples), in the model's parameter order.
  std::vector<float> meanGradient(const std::vector<size_t>& samples) const;
  // g^T direction for samples that need not be in the data set (counterexamples: an elite's L, S
  // and A with another image or instruction), batched like score(). Their state and action
  // follow the data set's state_names / action_names.
  std::vector<double> scoreSamples(const std::vector<Sample>& samples,
                                   const std::vector<float>& direction,
                                   uint32_t chunk_size = 256) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftncfm::influence
