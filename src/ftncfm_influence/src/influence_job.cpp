#include "ftncfm_influence/influence_job.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "ftncfm_core/blob_cache.h"
#include "ftncfm_influence/elite_selection.h"
#include "ftncfm_influence/influence_journal.h"

namespace ftncfm::influence {
void InfluenceJobParams::validate() const {
  if (dataset_path.empty()) throw std::invalid_argument("dataset_path is empty");
  if (model_path.empty()) throw std::invalid_argument("model_path is empty");
  validateOptions();
}

void InfluenceJobParams::validateOptions() const {
  if (chunk_size == 0) throw std::invalid_argument("chunk_size must be positive");
  if (chunks_per_shard == 0) throw std::invalid_argument("chunks_per_shard must be positive");
  if (!(elite_fraction > 0 && elite_fraction <= 1)) {
    throw std::invalid_argument("elite_fraction must be in (0, 1]");
  }
  if (!(heartbeat_timeout > 0)) throw std::invalid_argument("heartbeat_timeout must be positive");
  if (!(central_difference_step > 0 && central_difference_step < 1)) {
    throw std::invalid_argument("central_difference_step must be in (0, 1)");
  }
  if (lissa.depth <= 0) throw std::invalid_argument("lissa depth must be positive");
  if (lissa.minibatch_size <= 0) throw std::invalid_argument("lissa minibatch_size must be > 0");
  if (lissa.repeats <= 0) throw std::invalid_argument("lissa repeats must be positive");
  if (!(lissa.damping > 0)) throw std::invalid_argument("lissa damping must be positive");
  if (!(lissa.scale >= 0)) throw std::invalid_argument("lissa scale must be >= 0 (0 = auto)");
  if (!(lissa.scale_margin > 0)) throw std::invalid_argument("lissa scale_margin must be positive");
  if (lissa.power_iterations <= 0) {
    throw std::invalid_argument("lissa power_iterations must be positive");
  }
  if (lissa.power_batch_size <= 0) {
    throw std::invalid_argument("lissa power_batch_size must be positive");
  }
  if (!(lissa.jvp_relative_step > 0 && lissa.jvp_relative_step < 1)) {
    throw std::invalid_argument("lissa jvp_relative_step must be in (0, 1)");
  }
}

ScoringOptions InfluenceJobParams::scoringOptions() const {
  ScoringOptions options;
  options.chunk_size = chunk_size;
  options.method = scoring_method;
  options.relative_step = central_difference_step;
  return options;
}

InfluenceScoringJob::InfluenceScoringJob(const InfluenceJobParams& params,
                                         const ProgressSink& progress, const CancelToken& cancel)
    : params_(params), scheduler_(0, params.heartbeat_timeout > 0 ? params.heartbeat_timeout : 1) {
  params_.validate();
  const auto report = [&](const std::string& stage, uint64_t done, uint64_t total, double eta) {
    if (!progress) return;
    Progress p;
    p.stage = stage;
    p.done = done;
    p.total = total;
    p.eta_seconds = eta;
    progress(p);
  };
  report("load", 0, 2, -1);
  dataset_blob_ = describeBlob(params_.dataset_path);
  model_blob_ = describeBlob(params_.model_path);
  engine_ = std::make_unique<InfluenceEngine>(params_.dataset_path, params_.model_path);
  report("load", 2, 2, 0);
  cancel.throwIfCancelled();

  const Dataset& data = engine_->dataset();
  std::set<std::string> present;
  for (const Sample& s : data.samples) present.insert(s.task);
  std::vector<std::string> names;
  if (params_.tasks.empty()) {
    names.assign(present.begin(), present.end());
  } else {
    const std::set<std::string> wanted(params_.tasks.begin(), params_.tasks.end());
    for (const auto& task : wanted) {
      if (!present.count(task)) {
        throw std::invalid_argument("task '" + task + "' is not in the data set " +
                                    params_.dataset_path);
      }
    }
    names.assign(wanted.begin(), wanted.end());
  }

  std::vector<InfluenceEngine::TaskValidation> validations;
  for (const auto& name : names) {
    InfluenceEngine::TaskValidation task{name, {}};
    for (size_t i : data.validation_indices) {
      if (data.samples[i].task == name) task.validation.push_back(i);
    }
    std::vector<uint32_t> scored;
    for (size_t i : data.train_indices) {
      if (data.samples[i].task == name) scored.push_back(static_cast<uint32_t>(i));
    }
    if (task.validation.empty()) {
      throw std::invalid_argument("task '" + name + "' has no validation samples in " +
                                  params_.dataset_path + ": s_val is the mean over them");
    }
    validations.push_back(std::move(task));
    scored_.push_back(std::move(scored));
  }
  if (params_.batch_tasks) {
    report("s_val", 0, names.size(), -1);
    tasks_ = engine_->solveTasks(validations, params_.lissa, params_.lissa.seed);
  } else {
    EtaEstimator eta;
    eta.start();
    for (size_t t = 0; t < validations.size(); ++t) {
      report("s_val", t, names.size(), eta.etaSeconds(t, names.size()));
      tasks_.push_back(engine_->solveTask(validations[t].task, validations[t].validation,
                                          params_.lissa, params_.lissa.seed + t));
      cancel.throwIfCancelled();
    }
  }
  for (size_t t = 0; t < tasks_.size(); ++t) tasks_[t].scored_samples = scored_[t].size();
  cancel.throwIfCancelled();
  report("s_val", names.size(), names.size(), 0);

  const uint32_t shard_len = params_.chunk_size * params_.chunks_per_shard;
  for (size_t t = 0; t < scored_.size(); ++t) {
    const auto n = static_cast<uint32_t>(scored_[t].size());
    for (uint32_t begin = 0; begin < n; begin += shard_len) {
      ScoringShard shard;
      shard.id = static_cast<uint32_t>(shards_.size());
      shard.task = t;
      shard.begin = begin;
      shard.end = std::min(n, begin + shard_len);
      shard.samples.assign(scored_[t].begin() + begin, scored_[t].begin() + shard.end);
      total_samples_ += shard.samples.size();
      shards_.push_back(std::move(shard));
    }
  }
  shard_scores_.resize(shards_.size());
  shard_worker_.resize(shards_.size());
  scheduler_ = ShardScheduler(shards_.size(), params_.heartbeat_timeout);
}

bool InfluenceScoringJob::acceptResult(uint32_t shard, const std::vector<double>& scores,
                                       const std::string& worker) {
  if (shard >= shards_.size()) {
    throw std::invalid_argument("shard " + std::to_string(shard) + " does not exist (" +
                                std::to_string(shards_.size()) + " shards)");
  }
  if (scores.size() != shards_[shard].samples.size()) {
    throw std::invalid_argument("shard " + std::to_string(shard) + " result has " +
                                std::to_string(scores.size()) + " scores, the shard has " +
                                std::to_string(shards_[shard].samples.size()) + " samples");
  }
  for (double s : scores) {
    if (!std::isfinite(s)) {
      throw std::invalid_argument("shard " + std::to_string(shard) + " result from " + worker +
                                  " has a non-finite score");
    }
  }
  if (!scheduler_.complete(shard, worker)) return false;
  shard_scores_[shard] = scores;
  shard_worker_[shard] = worker;
  samples_scored_ += scores.size();
  return true;
}

std::vector<double> InfluenceScoringJob::scoreShard(
    uint32_t shard, const InfluenceEngine::ChunkCallback& after_chunk) const {
  const ScoringShard& s = shards_.at(shard);
  return engine_->score(s.samples, tasks_[s.task].s_val, params_.scoringOptions(), after_chunk);
}

void InfluenceScoringJob::scoreAllLocally(const std::string& worker, const CancelToken& cancel,
                                          const ProgressSink& progress, InfluenceJournal* journal) {
  const auto check = [&cancel](size_t, size_t) { cancel.throwIfCancelled(); };
  for (auto shard = scheduler_.assign(worker, 0.0); shard; shard = scheduler_.assign(worker, 0.0)) {
    const std::vector<double>* journalled = journal ? journal->find(*shard) : nullptr;
    if (journalled) {
      acceptResult(*shard, *journalled, worker);
    } else {
      const std::vector<double> scores = scoreShard(*shard, check);
      if (journal) journal->append(*shard, scores, worker);
      acceptResult(*shard, scores, worker);
    }
    if (progress) {
      Progress p;
      p.stage = "scoring";
      p.done = samples_scored_;
      p.total = total_samples_;
      progress(p);
    }
  }
}

InfluenceResults InfluenceScoringJob::results(double seconds) const {
  if (!complete()) throw std::logic_error("influence job: results() before every shard is scored");
  InfluenceResults r;
  r.dataset_id = engine_->datasetId();
  r.model_id = model_blob_.checksum;
  r.dataset_path = params_.dataset_path;
  r.model_path = params_.model_path;
  r.tasks = tasks_;
  for (auto& t : r.tasks) t.s_val.clear();
  r.chunk_size = params_.chunk_size;
  r.chunks_per_shard = params_.chunks_per_shard;
  r.elite_fraction = params_.elite_fraction;
  r.scoring_method = scoringMethodName(params_.scoring_method);
  r.batch_tasks = params_.batch_tasks;
  r.lissa = params_.lissa;
  r.seconds = seconds;

  const Dataset& data = engine_->dataset();
  for (size_t t = 0; t < tasks_.size(); ++t) {
    const size_t first = r.records.size();
    for (const ScoringShard& shard : shards_) {
      if (shard.task != t) continue;
      for (size_t k = 0; k < shard.samples.size(); ++k) {
        InfluenceRow row;
        const Sample& sample = data.samples[shard.samples[k]];
        row.id = sample.id;
        row.task = sample.task;
        row.sample_index = shard.samples[k];
        row.base_score = shard_scores_[shard.id][k];
        row.refined_weight = row.base_score;
        row.worker_id = shard_worker_[shard.id];
        r.records.push_back(std::move(row));
      }
    }
    if (r.records.size() == first) continue;
    std::vector<double> scores;
    for (size_t i = first; i < r.records.size(); ++i) scores.push_back(r.records[i].base_score);
    const std::vector<int64_t> one_task(scores.size(), 0);
    for (int64_t pos : influence::selectElites(scores, one_task, params_.elite_fraction)) {
      r.records[first + static_cast<size_t>(pos)].elite = true;
    }
  }
  for (const ScoringShard& shard : shards_) {
    ShardLog log;
    log.id = shard.id;
    log.task = tasks_[shard.task].task;
    log.begin = shard.begin;
    log.end = shard.end;
    log.attempts = scheduler_.attempts(shard.id);
    log.scored_by = scheduler_.scoredBy(shard.id);
    r.shards.push_back(std::move(log));
  }
  return r;
}

}  // namespace ftncfm::influence
