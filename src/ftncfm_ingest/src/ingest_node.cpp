#include "ftncfm_ingest/ingest_node.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_ros/status_publisher.h"

namespace ftncfm::ingest {

IngestNode::IngestNode(ros::NodeHandle& private_nh) : nh_(private_nh) {}

int IngestNode::run() {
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
                      p.bags_done + (p.bags_done < p.bags_total ? 1 : 0), p.bags_total,
                      p.episodes_done, p.samples, p.bytes_done / 1e6, p.bytes_total / 1e6);
        status.running(progress, text);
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
      const std::string id = saveDatasetCache(result.dataset, cache_path);
      const std::string summary =
          result.report.summary() + "; data set " + id + " written to " + cache_path;
      ROS_INFO("ingest: %s", summary.c_str());
      status.succeeded(summary);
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

}  // namespace ftncfm::ingest
