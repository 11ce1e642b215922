#include "ftncfm_ingest/live_recorder.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <std_srvs/Trigger.h>

#include "ftncfm_ros/status_publisher.h"

namespace ftncfm::ingest {

namespace {

int64_t steadyNanoseconds() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::vector<std::string> recordedTopics(const IngestParams& params) {
  std::vector<std::string> names = {params.image_topic, params.compressed_image_topic};
  names.insert(names.end(), params.joint_state_topics.begin(), params.joint_state_topics.end());
  for (const std::string* topic : {&params.action_topic, &params.instruction_topic,
                                   &params.task_topic, &params.scene_spec_topic,
                                   &params.episode_topic, &params.tf_topic}) {
    names.push_back(*topic);
  }
  std::vector<std::string> topics;
  for (const std::string& name : names) {
    if (!name.empty() && std::find(topics.begin(), topics.end(), name) == topics.end()) {
      topics.push_back(name);
    }
  }
  return topics;
}

LiveRecorder::LiveRecorder(const IngestParams& params, const std::string& bag_path,
                           uint32_t queue_size) {
  try {
    const std::filesystem::path parent = std::filesystem::path(bag_path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    bag_.open(bag_path, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    throw std::runtime_error("live ingest: cannot create the recording '" + bag_path +
                             "': " + e.what());
  }
  // Global names: the ingest parameters name topics as recorded, not relative to this node.
  ros::NodeHandle root;
  for (const std::string& topic : recordedTopics(params)) {
    subscribers_.push_back(root.subscribe<topic_tools::ShapeShifter>(
        topic, queue_size,
        boost::function<void(const ros::MessageEvent<const topic_tools::ShapeShifter>&)>(
            [this, topic](const ros::MessageEvent<const topic_tools::ShapeShifter>& event) {
              record(event, topic);
            })));
  }
}

void LiveRecorder::record(const ros::MessageEvent<const topic_tools::ShapeShifter>& event,
                          const std::string& topic) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!bag_.isOpen()) return;
  ros::Time received = ros::Time::now();
  if (received < ros::TIME_MIN) {
    // Sim time before the first /clock: the bag cannot hold time 0; the earliest time keeps order.
    if (!warned_zero_time_) {
      ROS_WARN("live ingest: a message on %s arrived before the first /clock", topic.c_str());
      warned_zero_time_ = true;
    }
    received = ros::TIME_MIN;
  }
  bag_.write(topic, received, *event.getConstMessage(), event.getConnectionHeaderPtr());
  ++messages_;
  last_message_ns_ = steadyNanoseconds();
}

double LiveRecorder::idleSeconds() const {
  const int64_t last = last_message_ns_;
  return last < 0 ? -1.0 : (steadyNanoseconds() - last) * 1e-9;
}

void LiveRecorder::close() {
  for (ros::Subscriber& subscriber : subscribers_) subscriber.shutdown();
  subscribers_.clear();
  std::lock_guard<std::mutex> lock(mutex_);
  if (bag_.isOpen()) bag_.close();
}

bool liveMode(const ros::NodeHandle& private_nh) {
  const std::string mode = private_nh.param<std::string>("mode", "files");
  if (mode != "files" && mode != "live") {
    throw std::invalid_argument("ingest_node: ~mode must be 'files' or 'live', not '" + mode + "'");
  }
  return mode == "live";
}

std::string recordLiveBag(ros::NodeHandle& private_nh, const IngestParams& params,
                          ftncfm_ros::StatusPublisher& status, const CancelToken& cancel) {
  if (!params.bag_paths.empty()) {
    throw std::invalid_argument(
        "ingest_node: ~bag_paths must be empty in live mode (the recording is ~live_bag)");
  }
  const std::string bag_path = private_nh.param<std::string>("live_bag", "data/live.bag");
  const double idle_timeout_s = private_nh.param("idle_timeout_s", 5.0);
  const int queue_size = private_nh.param("live_queue_size", 1000);
  if (!(idle_timeout_s >= 0.0)) {
    throw std::invalid_argument(
        "ingest_node: ~idle_timeout_s must be >= 0 (0 = only ~finish_recording ends it)");
  }
  if (queue_size < 1) throw std::invalid_argument("ingest_node: ~live_queue_size must be >= 1");
  IngestParams checked = params;  // a bad parameter is reported now, not after the whole replay
  checked.bag_paths = {bag_path};
  checked.validate();

  std::atomic<bool> finish_requested{false};
  ros::ServiceServer finish_service =
      private_nh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
          "finish_recording", [&](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
            finish_requested = true;
            res.success = true;
            res.message = "recording ends; ingesting " + bag_path;
            return true;
          });
  LiveRecorder recorder(params, bag_path, static_cast<uint32_t>(queue_size));
  const std::string ends = idle_timeout_s > 0.0 ? "after " + std::to_string(idle_timeout_s) +
                                                      " s without messages or on "
                                                : "only on ";
  ROS_INFO("ingest: recording %zu topics into %s (ends %s%s)", recordedTopics(params).size(),
           bag_path.c_str(), ends.c_str(), finish_service.getService().c_str());
  Progress progress;
  progress.stage = "record";
  std::string reason;
  while (reason.empty()) {
    if (cancel.cancelled()) {
      recorder.close();
      throw Cancelled();
    }
    progress.done = recorder.messages();
    status.running(progress, "recording live topics: " + std::to_string(progress.done) +
                                 " messages into " + bag_path);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const double idle = recorder.idleSeconds();
    if (finish_requested) {
      reason = "finish_recording was called";
    } else if (idle_timeout_s > 0.0 && idle >= idle_timeout_s) {
      reason = "no message for " + std::to_string(idle) + " s";
    }
  }
  recorder.close();
  if (recorder.messages() == 0) {
    throw std::runtime_error("live ingest: no message arrived on the ingest topics before " +
                             reason);
  }
  ROS_INFO("ingest: recorded %lu messages into %s (%s)",
           static_cast<unsigned long>(recorder.messages()), bag_path.c_str(), reason.c_str());
  return bag_path;
}

}  // namespace ftncfm::ingest
