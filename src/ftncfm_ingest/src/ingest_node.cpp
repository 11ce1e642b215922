#include "ftncfm_ingest/ingest_node.h"

#include <ftncfm_msgs/IngestBagsAction.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/job_files.h"
#include "ftncfm_ingest/bag_paths.h"
#include "ftncfm_ingest/live_recorder.h"
#include "ftncfm_ros/job_action_server.h"
#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/status_publisher.h"

namespace ftncfm::ingest {

CacheWritten ingestToCache(IngestParams params, const std::string& cache_path,
                           const std::function<void(const Progress&, const std::string&)>& report,
                           const CancelToken& cancel) {
  if (cache_path.empty()) throw std::invalid_argument("ingest: no cache path given");
  requireWritableFile("cache_path", cache_path);  // before the bags are read, not after
  params.bag_paths = expandBagPaths(params.bag_paths);
  auto last_log = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  EtaEstimator eta;
  const auto onProgress = [&](const IngestProgress& p) {
    Progress progress;
    progress.stage = "ingest";
    progress.done = p.messages_done;
    progress.total = p.messages_total;
    progress.eta_seconds = eta.etaSeconds(p.bytes_done, p.bytes_total);
    char text[256];
    std::snprintf(text, sizeof(text), "bag %zu/%zu, %zu episodes, %zu samples, %.1f/%.1f MB",
                  p.bags_done + (p.bags_done < p.bags_total ? 1 : 0), p.bags_total, p.episodes_done,
                  p.samples, p.bytes_done / 1e6, p.bytes_total / 1e6);
    report(progress, text);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_log > std::chrono::seconds(2)) {
      ROS_INFO("ingest: %s", text);
      last_log = now;
    }
  };
  const IngestResult result = ingestBags(params, onProgress, &cancel);
  for (const auto& skipped : result.report.skipped) {
    ROS_WARN("ingest: skipped %s/%s: %s", skipped.bag.c_str(), skipped.episode.c_str(),
             skipped.reason.c_str());
  }
  for (const auto& warning : result.report.warnings) ROS_WARN("ingest: %s", warning.c_str());
  CacheWritten written;
  written.dataset_id = saveDatasetCache(result.dataset, cache_path);
  written.report = result.report;
  written.train_samples = result.dataset.train_indices.size();
  written.validation_samples = result.dataset.validation_indices.size();
  written.summary =
      result.report.summary() + "; data set " + written.dataset_id + " written to " + cache_path;
  ROS_INFO("ingest: %s", written.summary.c_str());
  return written;
}

IngestNode::IngestNode(ros::NodeHandle& private_nh) : nh_(private_nh) {}

int IngestNode::run() { return nh_.param("serve_action", false) ? serveAction() : runOnce(); }

int IngestNode::runOnce() {
  ftncfm_ros::StatusPublisher status(nh_, "status", ros::this_node::getName());
  const bool keep_alive = nh_.param("keep_alive", false);
  const std::string cache_path = nh_.param<std::string>("cache_path", "data/dataset.ftds");
  std::atomic<int> exit_code{1};
  std::atomic<bool> finished{false};
  CancelToken cancel;

  // The ingest runs on its own thread; the main thread keeps ROS (status, shutdown) responsive.
  std::thread worker([&] {
    try {
      IngestParams params;
      params.loadFromROS(nh_);
      requireWritableFile("cache_path", cache_path);  // before a live recording too
      // ~mode live: the data arrives on topics; record it first, then ingest that bag as a file.
      if (liveMode(nh_)) params.bag_paths = {recordLiveBag(nh_, params, status, cancel)};
      const CacheWritten written = ingestToCache(
          params, cache_path,
          [&](const Progress& progress, const std::string& text) {
            status.running(progress, text);
          },
          cancel);
      status.succeeded(written.summary);
      exit_code = 0;
    } catch (const Cancelled&) {
      status.cancelled("ingest cancelled by shutdown");
      ROS_WARN("ingest: cancelled");
    } catch (const std::exception& e) {
      status.failed(e.what());
      ROS_ERROR("ingest failed: %s", e.what());
    }
    finished = true;
  });
  while (ros::ok() && (!finished || keep_alive)) {
    ros::spinOnce();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  cancel.cancel();
  worker.join();
  return exit_code;
}

int IngestNode::serveAction() {
  using Server = ftncfm_ros::JobActionServer<ftncfm_msgs::IngestBagsAction>;
  const ros::NodeHandle nh = nh_;
  Server server(nh_, "ingest_bags",
                [nh](const ftncfm_msgs::IngestBagsGoal& goal, const ProgressSink& sink,
                     const CancelToken& cancel) {
                  if (goal.bag_paths.empty()) {
                    throw std::invalid_argument("IngestBags goal names no bags");
                  }
                  IngestParams params;  // the node's parameters, re-read per goal
                  params.loadFromROS(nh);
                  params.bag_paths = goal.bag_paths;
                  if (!goal.image_topic.empty()) params.image_topic = goal.image_topic;
                  if (!goal.action_topic.empty()) params.action_topic = goal.action_topic;
                  if (!goal.instruction_topic.empty()) {
                    params.instruction_topic = goal.instruction_topic;
                  }
                  if (!goal.joint_state_topics.empty()) {
                    params.joint_state_topics = goal.joint_state_topics;
                  }
                  if (!goal.segmentation.empty()) params.set("segmentation", {goal.segmentation});
                  const CacheWritten written = ingestToCache(
                      params, goal.cache_path,
                      [&](const Progress& progress, const std::string&) { sink(progress); },
                      cancel);
                  ftncfm_msgs::IngestBagsResult result;
                  result.cache_path = goal.cache_path;
                  result.dataset_id = written.dataset_id;
                  result.bags = written.report.bags_read;
                  result.episodes = written.report.episodes_kept;
                  result.samples = written.report.samples;
                  result.train_samples = written.train_samples;
                  result.validation_samples = written.validation_samples;
                  result.skipped_episodes = written.report.skipped.size();
                  result.summary = written.summary;
                  return result;
                });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ros::waitForShutdown();
  return ftncfm_ros::masterRestartExitStatus();  // non-zero: respawn brings it back
}

}  // namespace ftncfm::ingest
