#include "ftncfm_influence/influence_coordinator.h"

#include <ftncfm_msgs/InfluenceRecordArray.h>

#include <ftncfm_msgs/InfluenceSummary.h>
#include "ftncfm_core/job_files.h"
#include "ftncfm_influence/influence_options.h"
#include "ftncfm_influence/record_conversions.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>
#include <thread>

#include "ftncfm_models/policy_model.h"
#include "ftncfm_ros/conversions.h"
#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/parameter.h"

namespace ftncfm::influence {

using models::setTorchThreads;
namespace {

using ftncfm_ros::getPositiveParam;

int64_t positiveInt(const ros::NodeHandle& nh, const std::string& name, int64_t fallback) {
  return getPositiveParam<int>(nh, name, static_cast<int>(fallback));
}

std::string defaultOutputPath(const std::string& dataset_path) {
  std::filesystem::path p(dataset_path);
  return (p.parent_path() / (p.stem().string() + ".influence.json")).string();
}

}  // namespace

InfluenceCoordinatorParams InfluenceCoordinatorParams::loadFromROS(const ros::NodeHandle& nh) {
  InfluenceCoordinatorParams p;
  // The job's options through the table the ftncfm_influence command shares (lissa/depth, ...).
  ftncfm_ros::loadTextParameters(nh, influenceOptionNames(),
                                 [&p](const std::string& name, const std::vector<std::string>& v) {
                                   setInfluenceOption(p.defaults, name, v);
                                 });
  try {
    p.defaults.validateOptions();
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("parameters under " + nh.getNamespace() + ": " + error.what());
  }
  p.no_worker_timeout = getPositiveParam(nh, "no_worker_timeout", p.no_worker_timeout);
  p.retry_after = getPositiveParam(nh, "retry_after", p.retry_after);
  p.max_blob_piece_bytes = static_cast<uint32_t>(
      positiveInt(nh, "max_blob_piece_bytes", static_cast<int64_t>(p.max_blob_piece_bytes)));
  p.threads = static_cast<int>(positiveInt(nh, "threads", p.threads));
  return p;
}

InfluenceCoordinator::InfluenceCoordinator(ros::NodeHandle& private_nh,
                                           const InfluenceCoordinatorParams& params)
    : params_(params),
      records_pub_(private_nh.advertise<ftncfm_msgs::InfluenceRecordArray>("records", 1, true)),
      summary_pub_(private_nh.advertise<ftncfm_msgs::InfluenceSummary>("summary", 1, true)),
      heartbeats_(
          private_nh.subscribe("heartbeats", 100, &InfluenceCoordinator::onHeartbeat, this)),
      request_shard_(
          private_nh.advertiseService("request_shard", &InfluenceCoordinator::requestShard, this)),
      submit_shard_(
          private_nh.advertiseService("submit_shard", &InfluenceCoordinator::submitShard, this)),
      blobs_(private_nh, "fetch_blob", params.max_blob_piece_bytes),
      server_(private_nh, "score_influence",
              [this](const auto& goal, const auto& progress, const auto& cancel) {
                return run(goal, progress, cancel);
              }) {
  setTorchThreads(params_.threads);
  server_.status().idle("waiting for a ScoreInfluence goal");
}

InfluenceJobParams InfluenceCoordinator::jobParams(
    const ftncfm_msgs::ScoreInfluenceGoal& goal) const {
  InfluenceJobParams p = params_.defaults;
  p.dataset_path = goal.dataset_path;
  p.model_path = goal.model_path;
  p.tasks = goal.tasks;
  if (goal.depth > 0) p.lissa.depth = goal.depth;
  if (goal.damping > 0) p.lissa.damping = goal.damping;
  if (goal.scale > 0) p.lissa.scale = goal.scale;
  if (goal.minibatch > 0) p.lissa.minibatch_size = goal.minibatch;
  if (goal.repeats > 0) p.lissa.repeats = goal.repeats;
  p.lissa.seed = goal.seed;
  return p;
}

ftncfm_msgs::ScoreInfluenceResult InfluenceCoordinator::run(
    const ftncfm_msgs::ScoreInfluenceGoal& goal, const ProgressSink& progress,
    const CancelToken& cancel) {
  const double start = monotonicSeconds();
  const std::string output_path =
      goal.output_path.empty() ? defaultOutputPath(goal.dataset_path) : goal.output_path;
  // Before loading and solving s_val, not after the whole scoring (issue 15).
  requireInputFile("dataset_path", goal.dataset_path);
  requireInputFile("model_path", goal.model_path);
  requireWritableFile("output_path", output_path);
  const std::string journal_path = influenceJournalPath(output_path);
  requireWritableFile("output_path's journal", journal_path);
  auto job = std::make_shared<InfluenceScoringJob>(jobParams(goal), progress, cancel);
  // s_val is deterministic (same inputs, settings, threads and build): a journal of this key holds
  // shards of exactly this job, taken as scored; a journal of another key is replaced.
  auto journal = std::make_shared<InfluenceJournal>(journal_path, *job, params_.threads);
  if (journal->replacedOther()) {
    ROS_WARN_STREAM("influence_coordinator: " << journal_path
                                              << " was written for other inputs or settings: "
                                                 "replaced");
  }
  for (uint32_t shard : journal->shards()) {
    const std::string worker = journal->worker(shard);
    job->acceptResult(shard, *journal->find(shard), worker.empty() ? "journal" : worker);
  }
  if (journal->restored() > 0) {
    ROS_INFO_STREAM("influence_coordinator: resuming: " << journal->restored() << " of "
                                                        << job->shards().size() << " shards from "
                                                        << journal_path);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = job;
    journal_ = journal;
    journal_error_.clear();
    job_id_ =
        job->datasetId() + "-" + job->modelBlob().checksum + "-" + std::to_string(++job_counter_);
    blobs_.serve({job->datasetBlob(), job->modelBlob()});
    last_heartbeat_.clear();
  }
  // A cancel abandons the job, journal and all (nothing partial stays behind); a crash or an
  // error keeps the journal, so the same goal sent again resumes. Declared first, so it runs
  // after clear_job: no late submission can write to the removed file.
  struct RemoveJournalOnCancel {
    InfluenceJournal& journal;
    const CancelToken& cancel;
    ~RemoveJournalOnCancel() {
      if (cancel.cancelled()) journal.remove();
    }
  } remove_journal_on_cancel{*journal, cancel};
  // Whatever happens below, workers must stop getting (and delivering to) this job.
  struct ClearJob {
    InfluenceCoordinator* self;
    ~ClearJob() {
      std::lock_guard<std::mutex> lock(self->mutex_);
      self->job_.reset();
      self->journal_.reset();
      self->job_id_.clear();
    }
  } clear_job{this};

  EtaEstimator eta;
  eta.start();
  double last_live = monotonicSeconds();
  // A restarted master leaves the workers unable to find request_shard: end the job saying so.
  ftncfm_ros::MasterWatch master(request_shard_.getService(), params_.no_worker_timeout);
  const uint64_t total = job->totalSamples();
  while (true) {
    cancel.throwIfCancelled();
    uint64_t done = 0;
    const std::string master_lost = master.check(monotonicSeconds());
    if (!master_lost.empty()) throw std::runtime_error(master_lost);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double now = monotonicSeconds();
      for (uint32_t shard : job->scheduler().expire(now)) {
        ROS_WARN_STREAM("influence_coordinator: shard " << shard << " timed out (no heartbeat for "
                                                        << job->params().heartbeat_timeout
                                                        << " s); it will be reassigned");
      }
      if (!journal_error_.empty()) throw std::runtime_error(journal_error_);
      if (job->complete()) break;
      if (job->scheduler().liveWorkers(now) > 0) last_live = now;
      if (now - last_live > params_.no_worker_timeout) {
        throw std::runtime_error(
            "no influence_worker was alive for " + std::to_string(params_.no_worker_timeout) +
            " s (no_worker_timeout) with " +
            std::to_string(job->shards().size() - job->scheduler().completedCount()) +
            " shards open: start influence_worker nodes");
      }
      done = std::min<uint64_t>(total, job->samplesScored() + samplesInFlight());
    }
    Progress p;
    p.stage = "scoring";
    p.done = done;
    p.total = total;
    p.eta_seconds = eta.etaSeconds(done, total);
    progress(p);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  Progress finished;
  finished.stage = "scoring";
  finished.done = finished.total = total;
  finished.eta_seconds = 0;
  progress(finished);

  InfluenceResults results;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    results = job->results(monotonicSeconds() - start);
  }
  cancel.throwIfCancelled();  // last point at which a cancel leaves nothing behind
  writeInfluenceResults(results, output_path);
  journal->remove();  // the results hold every shard now
  publishResults(results, output_path);

  ftncfm_msgs::ScoreInfluenceResult result;
  result.output_path = output_path;
  result.samples_scored = static_cast<uint32_t>(results.records.size());
  result.seconds = results.seconds;
  return result;
}

uint64_t InfluenceCoordinator::samplesInFlight() const {
  uint64_t in_flight = 0;
  for (const auto& [worker, beat] : last_heartbeat_) {
    if (beat.job_id != job_id_ || beat.state != ftncfm_msgs::WorkerHeartbeat::SCORING) continue;
    if (beat.shard_id >= job_->shards().size() || job_->scheduler().isComplete(beat.shard_id)) {
      continue;
    }
    const uint64_t size = job_->shards()[beat.shard_id].samples.size();
    in_flight += std::min<uint64_t>(
        size, static_cast<uint64_t>(beat.chunks_done) * job_->params().chunk_size);
  }
  return in_flight;
}

void InfluenceCoordinator::publishResults(const InfluenceResults& results,
                                          const std::string& path) {
  const ros::Time stamp = ros::Time::now();
  ftncfm_msgs::InfluenceRecordArray array;
  array.header.stamp = stamp;
  array.dataset_id = results.dataset_id;
  array.model_id = results.model_id;
  ftncfm_msgs::InfluenceSummary summary;
  summary.header.stamp = stamp;
  summary.dataset_id = results.dataset_id;
  summary.model_id = results.model_id;
  summary.output_path = path;
  summary.min_score = std::numeric_limits<double>::infinity();
  summary.max_score = -std::numeric_limits<double>::infinity();
  std::set<std::string> workers;
  double sum = 0;
  for (const InfluenceRow& row : results.records) {
    array.records.push_back(toRos(row));
    sum += row.base_score;
    summary.min_score = std::min(summary.min_score, row.base_score);
    summary.max_score = std::max(summary.max_score, row.base_score);
    summary.elites += row.elite ? 1 : 0;
    workers.insert(row.worker_id);
  }
  summary.samples = static_cast<uint32_t>(results.records.size());
  if (results.records.empty()) summary.min_score = summary.max_score = 0;
  summary.mean_score = results.records.empty() ? 0.0 : sum / results.records.size();
  summary.tasks = static_cast<uint32_t>(results.tasks.size());
  summary.workers = static_cast<uint32_t>(workers.size());
  summary.shards = static_cast<uint32_t>(results.shards.size());
  for (const ShardLog& s : results.shards) {
    summary.shards_reassigned += s.attempts.empty() ? 0 : s.attempts.size() - 1;
  }
  summary.seconds = results.seconds;
  records_pub_.publish(array);
  summary_pub_.publish(summary);
}

bool InfluenceCoordinator::requestShard(ftncfm_msgs::RequestShard::Request& req,
                                        ftncfm_msgs::RequestShard::Response& res) {
  res.assigned = false;
  res.retry_after = params_.retry_after;
  if (req.worker_id.empty()) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!job_) return true;
  const auto shard = job_->scheduler().assign(req.worker_id, monotonicSeconds());
  if (!shard) return true;
  const ScoringShard& s = job_->shards()[*shard];
  const TaskSolution& task = job_->tasks()[s.task];
  res.assigned = true;
  res.job_id = job_id_;
  res.shard_id = *shard;
  res.task = task.task;
  res.sample_indices = s.samples;
  res.chunk_size = job_->params().chunk_size;
  // The job's method travels with every shard, so workers and the local path score alike.
  const ScoringOptions scoring = job_->params().scoringOptions();
  res.scoring_method = scoringMethodName(scoring.method);
  res.relative_step = scoring.relative_step;
  res.s_val = task.s_val;
  res.dataset_checksum = job_->datasetBlob().checksum;
  res.dataset_bytes = job_->datasetBlob().bytes;
  res.model_checksum = job_->modelBlob().checksum;
  res.model_bytes = job_->modelBlob().bytes;
  ROS_INFO_STREAM("influence_coordinator: shard " << *shard << " (" << s.samples.size()
                                                  << " samples of '" << task.task << "') -> "
                                                  << req.worker_id);
  return true;
}

bool InfluenceCoordinator::submitShard(ftncfm_msgs::SubmitShard::Request& req,
                                       ftncfm_msgs::SubmitShard::Response& res) {
  const auto& result = req.result;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!job_ || result.job_id != job_id_) {
    res.accepted = false;
    res.reason = "no such job (finished or cancelled)";
    return true;
  }
  try {
    res.accepted = job_->acceptResult(result.shard_id, result.scores, result.worker_id);
    res.reason = res.accepted ? "" : "duplicate: shard already scored";
    if (res.accepted) {
      try {
        journal_->append(result.shard_id, result.scores, result.worker_id);
      } catch (const std::exception& err) {
        // Kept in memory (the job can still finish), but a relaunch could not resume it: the job
        // ends saying why rather than run on without its safety net.
        journal_error_ = err.what();
      }
    }
  } catch (const std::exception& err) {
    res.accepted = false;
    res.reason = err.what();
  }
  if (!res.accepted) {
    ROS_WARN_STREAM("influence_coordinator: result of shard " << result.shard_id << " from "
                                                              << result.worker_id
                                                              << " dropped: " << res.reason);
  }
  return true;
}

void InfluenceCoordinator::onHeartbeat(const ftncfm_msgs::WorkerHeartbeat::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_heartbeat_[msg->worker_id] = *msg;
  if (job_) job_->scheduler().heartbeat(msg->worker_id, monotonicSeconds());
}

}  // namespace ftncfm::influence
