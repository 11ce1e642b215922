// Stage 1 as a job, ROS-free: load the data set cache and the guide checkpoint, compute s_val per
// task (from that task's validation samples), cut every task's training samples into shards on the
// fixed chunk grid, collect shard results (from workers or in-process) and merge them into
// records. The shard layout depends only on the data and chunk_size / chunks_per_shard, never on
// the number of workers, so the scores do not depend on K (bit for bit, same thread count).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_core/blob_cache.h"
#include "ftncfm_core/progress.h"
#include "ftncfm_core/shard_scheduler.h"
#include "ftncfm_influence/influence_engine.h"
#include "ftncfm_influence/influence_results.h"

namespace ftncfm::influence {

class InfluenceJournal;

struct InfluenceJobParams {
  std::string dataset_path;
  std::string model_path;
  std::vector<std::string> tasks;  // [] = every task of the data set
  LissaParams lissa;
  uint32_t chunk_size = 256;       // samples per batched directional derivative
  uint32_t chunks_per_shard = 4;   // shard size in chunks (the unit of work a worker takes)
  double elite_fraction = 0.05;    // top fraction per task, at least one
  double heartbeat_timeout = 5.0;  // seconds; see ShardScheduler
  // true: every task's s_val in one solve on shared minibatches (InfluenceEngine::solveTasks), each
  // task with seed lissa.seed: bitwise what solving that task alone with lissa.seed gives, with one
  // scale estimate and one forward graph per step for all tasks. false: one task at a time with
  // seed lissa.seed + task position (independent minibatch draws per task, the earlier layout).
  bool batch_tasks = true;
  // How Score_base is computed (ScoringOptions: method, relative_step), locally by scoreShard
  // and by the influence workers (RequestShard carries it). Forward mode: exact up to float
  // rounding (Pearson 1 - 2e-14 against double backward on the guide) at a third of the cost
  // (docs/results/influence_bench_benchmark.json).
  ScoringMethod scoring_method = ScoringMethod::kForward;
  double central_difference_step = ScoringOptions{}.relative_step;

  // Throws std::invalid_argument naming the bad field: validateOptions() and the paths.
  void validate() const;
  // Every field but the paths (for defaults read before a goal names the files).
  void validateOptions() const;
  // chunk_size, scoring_method and central_difference_step as the scorer takes them.
  ScoringOptions scoringOptions() const;
};

// A file the job serves to workers.
struct ScoringShard {
  uint32_t id = 0;
  size_t task = 0;     // index into tasks()
  uint32_t begin = 0;  // positions in the task's scored list, on the chunk grid
  uint32_t end = 0;
  std::vector<uint32_t> samples;  // data set indices, scored in this order
};

class InfluenceScoringJob {
 public:
  // Loads, verifies and solves s_val for every task (stage "s_val": done/total = tasks); checks
  // `cancel` between tasks (throws Cancelled). Throws on bad files, unknown task names or a task
  // without validation samples.
  InfluenceScoringJob(const InfluenceJobParams& params, const ProgressSink& progress,
                      const CancelToken& cancel);

  const InfluenceJobParams& params() const { return params_; }
  const std::vector<TaskSolution>& tasks() const { return tasks_; }
  const std::vector<ScoringShard>& shards() const { return shards_; }
  const BlobInfo& datasetBlob() const { return dataset_blob_; }
  const BlobInfo& modelBlob() const { return model_blob_; }
  const std::string& datasetId() const { return engine_->datasetId(); }
  const InfluenceEngine& engine() const { return *engine_; }
  size_t totalSamples() const { return total_samples_; }
  size_t samplesScored() const { return samples_scored_; }

  ShardScheduler& scheduler() { return scheduler_; }
  const ShardScheduler& scheduler() const { return scheduler_; }

  // Stores a shard's scores; the first result wins (true), a duplicate is dropped (false). Throws
  // std::invalid_argument for an unknown shard, a wrong number of scores or a non-finite score.
  bool acceptResult(uint32_t shard, const std::vector<double>& scores, const std::string& worker);

  // In-process scoring of one shard, and of all open shards under the name `worker`.
  std::vector<double> scoreShard(uint32_t shard,
                                 const InfluenceEngine::ChunkCallback& after_chunk = {}) const;
  // `progress` (stage "scoring", done / total = samples) after every shard. With a journal, a
  // shard it holds is taken from it and every shard scored here is appended to it before it
  // counts as done.
  void scoreAllLocally(const std::string& worker, const CancelToken& cancel,
                       const ProgressSink& progress = {}, InfluenceJournal* journal = nullptr);

  bool complete() const { return scheduler_.done(); }
  // Records with elites per task, the shard log and the diagnostics; throws std::logic_error if a
  // shard is still open.
  InfluenceResults results(double seconds) const;

 private:
  InfluenceJobParams params_;
  std::unique_ptr<InfluenceEngine> engine_;
  BlobInfo dataset_blob_;
  BlobInfo model_blob_;
  std::vector<TaskSolution> tasks_;
  std::vector<std::vector<uint32_t>> scored_;  // per task: data set indices of its training samples
  std::vector<ScoringShard> shards_;
  std::vector<std::vector<double>> shard_scores_;
  std::vector<std::string> shard_worker_;
  ShardScheduler scheduler_;
  size_t total_samples_ = 0;
  size_t samples_scored_ = 0;
};

}  // namespace ftncfm::influence
