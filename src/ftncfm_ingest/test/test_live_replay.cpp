// `rosbag play --clock` of a recorded bag into ingest_node's live mode gives the data set the file
// ingest gives from the same bag: same samples, same ids, same data set id. live_replay.test ends
// the recording by the idle timeout, live_replay_finish.test (idle_timeout_s 0) by
// ~finish_recording. The node's status also reaches /diagnostics (status_diagnostics.h).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <ftncfm_msgs/PipelineStatus.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_srvs/Trigger.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_ingest/live_recorder.h"
#include "ftncfm_ingest/synthetic_bag.h"

namespace ftncfm::ingest {
namespace {

namespace fs = std::filesystem;

// Waits in wall time (sim time stands still between replays) until `done` holds.
bool waitFor(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

TEST(LiveReplay, EqualsFileIngestOfTheSameBag) {
  ros::NodeHandle node("/ingest");
  std::string live_bag, cache_path;
  double idle_timeout_s = -1.0;
  ASSERT_TRUE(node.getParam("live_bag", live_bag));
  ASSERT_TRUE(node.getParam("cache_path", cache_path));
  ASSERT_TRUE(node.getParam("idle_timeout_s", idle_timeout_s));

  std::mutex mutex;
  ftncfm_msgs::PipelineStatus status;
  bool diagnosed = false;  // /diagnostics showed the node's status task with its stage
  ros::NodeHandle root;
  ros::Subscriber status_sub = root.subscribe<ftncfm_msgs::PipelineStatus>(
      "/ingest/status", 10, [&](const ftncfm_msgs::PipelineStatusConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        status = *msg;
      });
  ros::Subscriber diagnostics_sub = root.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& msg) {
        for (const auto& s : msg->status) {
          if (s.name.find("/ingest/status") == std::string::npos) continue;
          for (const auto& kv : s.values) {
            if (kv.key == "stage" && kv.value == "record") {
              std::lock_guard<std::mutex> lock(mutex);
              diagnosed = true;
            }
          }
        }
      });
  const auto current = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return status;
  };

  // The recording: the recorder's layout, one episode with objects on /tf, a scene spec and a
  // task, under the basename the node records to (the ids name the bag).
  test::TempDir tmp("live_replay");
  const std::string source = tmp.file(fs::path(live_bag).filename().string());
  {
    SyntheticBagWriter writer(source);
    SyntheticEpisode episode;
    episode.steps = 20;
    episode.width = episode.height = 64;
    episode.task = "push";
    episode.scene_spec = R"({"objects": ["red_cube"]})";
    episode.tf_objects = {"red_cube"};
    writer.write(episode);
    writer.close();
  }
  IngestParams file_params;  // the node's very parameters, reading the file
  file_params.loadFromROS(node);
  file_params.bag_paths = {source};
  const Dataset expected = ingestBags(file_params).dataset;
  ASSERT_EQ(expected.samples.size(), 20u);

  ASSERT_TRUE(waitFor([&] { return current().progress.stage == "record"; }, 30.0))
      << "ingest_node did not start recording: " << current().message;
  // The node's subscribers connect to rosbag's publishers before the first message: rosbag
  // waits for them (bounded: a topic nobody subscribes to would hold it for ever).
  const std::string play = "timeout 60 rosbag play --clock -q --wait-for-subscribers " + source +
                           " > " + tmp.file("play.log") + " 2>&1";
  ASSERT_EQ(std::system(play.c_str()), 0) << play;
  if (idle_timeout_s == 0.0) {
    ros::ServiceClient finish = root.serviceClient<std_srvs::Trigger>("/ingest/finish_recording");
    ASSERT_TRUE(finish.waitForExistence(ros::Duration(10.0)));  // roscpp waits in wall time
    // The last messages in flight: the status counts every one the recorder has written.
    uint64_t played = 0;
    {
      rosbag::Bag bag(source, rosbag::bagmode::Read);
      played = rosbag::View(bag, rosbag::TopicQuery(recordedTopics(file_params))).size();
    }
    ASSERT_TRUE(waitFor([&] { return current().progress.done >= played; }, 30.0))
        << "the recorder wrote " << current().progress.done << " of " << played << " messages";
    EXPECT_EQ(current().state, ftncfm_msgs::PipelineStatus::RUNNING)
        << "without an idle timeout only the service ends the recording";
    std_srvs::Trigger call;
    ASSERT_TRUE(finish.call(call));
    EXPECT_TRUE(call.response.success);
  }
  ASSERT_TRUE(waitFor(
      [&] {
        const uint8_t state = current().state;
        return state == ftncfm_msgs::PipelineStatus::SUCCEEDED ||
               state == ftncfm_msgs::PipelineStatus::FAILED;
      },
      60.0));
  ASSERT_EQ(current().state, ftncfm_msgs::PipelineStatus::SUCCEEDED) << current().message;
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_TRUE(diagnosed) << "no /diagnostics status of /ingest/status at stage 'record'";
  }

  const Dataset live = loadDatasetCache(cache_path);
  ASSERT_EQ(live.samples.size(), expected.samples.size());
  for (size_t i = 0; i < live.samples.size(); ++i) {
    EXPECT_EQ(live.samples[i].id.bag, expected.samples[i].id.bag) << i;
    EXPECT_EQ(live.samples[i].id.episode, expected.samples[i].id.episode) << i;
    EXPECT_EQ(live.samples[i].id.step, expected.samples[i].id.step) << i;
  }
  EXPECT_EQ(datasetId(live), datasetId(expected)) << "the samples' content differs";
  std::error_code ignored;
  fs::remove_all(fs::path(live_bag).parent_path(), ignored);
  fs::remove_all(fs::path(cache_path).parent_path(), ignored);
}

}  // namespace
}  // namespace ftncfm::ingest

int main(int argc, char** argv) {
  ros::init(argc, argv, "test_live_replay");
  ::testing::InitGoogleTest(&argc, argv);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
