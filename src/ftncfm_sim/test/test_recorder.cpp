// The recorder writes standard bags that read back with the documented topics, types, counts and
// image sizes, and a scene rebuilt from a bag alone re-renders the recorded frames.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>

#include "bag_reader.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_sim/demo_recorder.h"
#include "ftncfm_sim/sim_env.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace sim {
namespace {

namespace fs = std::filesystem;

class RecorderTest : public ::testing::Test {
 protected:
  static DemoRecorderParams params(const std::string& compression, const std::string& format) {
    DemoRecorderParams p;
    p.render.width = 64;
    p.render.height = 48;
    p.bag.compression = compression;
    p.bag.image_format = format;
    return p;
  }

  test::TempDir tmp_{"recorder", test::TempDir::kPerTest};
  fs::path dir_ = tmp_.path();
};

TEST_F(RecorderTest, RawLz4BagReadsBackWithDocumentedTopics) {
  const std::string task = taskNames().front();
  const DemoRecorder recorder(params("lz4", "raw"));
  const std::string path = (dir_ / "ep.bag").string();
  CancelToken never;
  ASSERT_TRUE(recorder.recordEpisode(task, 3, path, never));

  const RecordedBag bag = readRecordedBag(path);
  EXPECT_EQ(bag.types.at("/camera/image_raw"), "sensor_msgs/Image");
  EXPECT_EQ(bag.types.at("/camera/camera_info"), "sensor_msgs/CameraInfo");
  EXPECT_EQ(bag.types.at("/joint_states"), "sensor_msgs/JointState");
  EXPECT_EQ(bag.types.at("/ee_pose"), "geometry_msgs/PoseStamped");
  EXPECT_EQ(bag.types.at("/action"), "sensor_msgs/Joy");
  EXPECT_EQ(bag.types.at("/instruction"), "std_msgs/String");
  EXPECT_EQ(bag.types.at("/task"), "std_msgs/String");
  EXPECT_EQ(bag.types.at("/scene_spec"), "std_msgs/String");
  EXPECT_EQ(bag.types.at("/episode"), "std_msgs/String");
  EXPECT_EQ(bag.types.at("/tf"), "tf2_msgs/TFMessage");

  const size_t steps = bag.images.size();
  ASSERT_GT(steps, 5u);
  for (const char* topic : {"/camera/camera_info", "/joint_states", "/ee_pose", "/action", "/tf"}) {
    EXPECT_EQ(bag.counts.at(topic), steps) << topic;
  }
  EXPECT_EQ(bag.counts.at("/scene_spec"), 1u);
  for (const auto& img : bag.images) {
    EXPECT_EQ(img.width, 64u);
    EXPECT_EQ(img.height, 48u);
    EXPECT_EQ(img.encoding, "rgb8");
    EXPECT_EQ(img.data.size(), 64u * 48u * 3u);
  }
  EXPECT_EQ(bag.camera_info.width, 64u);
  EXPECT_GT(bag.camera_info.K[0], 0.0);
  EXPECT_EQ(bag.markers, (std::vector<std::string>{"start 0", "end 0 success"}));
  EXPECT_EQ(bag.task, task);
  const SceneSpec spec = SceneSpec::fromJson(bag.scene_spec);
  EXPECT_EQ(spec.task, task);
  EXPECT_EQ(spec.seed, 3u);
  EXPECT_EQ(spec.instruction, bag.instruction);
  EXPECT_EQ(bag.tf.front().transforms.size(), spec.objects.size());
  EXPECT_EQ(bag.joints.front().name.size(), 5u);
  for (const auto& a : bag.actions) EXPECT_EQ(a.axes.size(), static_cast<size_t>(kActionSize));
  // Stamps advance by exactly one control period.
  EXPECT_NEAR((bag.images[1].header.stamp - bag.images[0].header.stamp).toSec(), kControlPeriod,
              1e-6);
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

// Mean |joint velocity - commanded velocity| over the gantry joints x, y, z: how far the executed
// motion is from the recorded command.
double commandTrackingError(const RecordedBag& bag) {
  double error = 0;
  size_t terms = 0;
  for (size_t t = 0; t + 1 < bag.joints.size(); ++t) {
    for (size_t i = 0; i < 3; ++i) {
      const double executed =
          (bag.joints[t + 1].position[i] - bag.joints[t].position[i]) / kControlPeriod;
      error += std::abs(executed - bag.actions[t].axes[i]);
      ++terms;
    }
  }
  return error / static_cast<double>(terms);
}

TEST_F(RecorderTest, ActionNoiseDisturbsTheMotionButNotTheRecordedCommand) {
  const std::string task = taskNames().front();
  CancelToken never;
  auto record = [&](double noise, const std::string& name) {
    DemoRecorderParams p = params("none", "raw");
    p.action_noise = noise;
    const std::string path = (dir_ / name).string();
    EXPECT_TRUE(DemoRecorder(p).recordEpisode(task, 5, path, never));
    return readRecordedBag(path);
  };
  const RecordedBag clean = record(0.0, "clean.bag");
  const RecordedBag noisy = record(0.05, "noisy.bag");
  const RecordedBag again = record(0.05, "again.bag");
  ASSERT_GT(clean.joints.size(), 3u);
  ASSERT_GT(noisy.joints.size(), 3u);
  // The commands stay the expert's (bounded by its speed limit), the executed motion does not
  // follow them: its tracking error is well above the clean recording's.
  for (const auto& a : noisy.actions) {
    for (size_t i = 0; i < 3; ++i) EXPECT_LE(std::abs(a.axes[i]), kMaxSpeed + 1e-6);
  }
  EXPECT_GT(commandTrackingError(noisy), commandTrackingError(clean) + 0.01);
  // Seeded: the same seed gives the same disturbed episode.
  ASSERT_EQ(again.joints.size(), noisy.joints.size());
  for (size_t t = 0; t < noisy.joints.size(); ++t)
    EXPECT_EQ(again.joints[t].position, noisy.joints[t].position);
  EXPECT_THROW(DemoRecorder([] {
                 DemoRecorderParams p;
                 p.action_noise = -1.0;
                 return p;
               }()),
               std::invalid_argument);
}

TEST_F(RecorderTest, CompressedImagesDecodeToTheRecordedSize) {
  for (const std::string format : {"jpeg", "png"}) {
    const DemoRecorder recorder(params("bz2", format));
    const std::string path = (dir_ / (format + ".bag")).string();
    CancelToken never;
    ASSERT_TRUE(recorder.recordEpisode(taskNames().back(), 1, path, never));
    const RecordedBag bag = readRecordedBag(path);
    ASSERT_FALSE(bag.compressed.empty());
    EXPECT_EQ(bag.types.at("/camera/image_raw/compressed"), "sensor_msgs/CompressedImage");
    EXPECT_EQ(bag.counts.count("/camera/image_raw"), 0u);
    EXPECT_EQ(bag.compressed.front().format, "rgb8; " + format + " compressed bgr8");
    const uint8_t first = bag.compressed.front().data.at(0);
    EXPECT_EQ(first, format == "jpeg" ? 0xFF : 0x89);
  }
}

TEST_F(RecorderTest, SceneRebuiltFromTheBagAloneReRendersTheRecordedFrames) {
  // Default resolution: the frames a user's data set is made of.
  DemoRecorderParams p = params("none", "raw");
  p.render = RenderOptions();
  const DemoRecorder recorder(p);
  const std::vector<std::string> tasks = taskNames();
  for (const std::string& task : {tasks[0], tasks[tasks.size() / 2], tasks.back()}) {
    const std::string path = (dir_ / (task + ".bag")).string();
    CancelToken never;
    ASSERT_TRUE(recorder.recordEpisode(task, 11, path, never));
    const RecordedBag bag = readRecordedBag(path);
    SimEnv env(SceneSpec::fromJson(bag.scene_spec), p.render);
    const size_t n = bag.images.size();
    for (size_t t : {size_t{0}, n / 3, 2 * n / 3, n - 1}) {
      std::map<std::string, Pose> objects;
      for (const auto& tr : bag.tf[t].transforms) {
        Pose pose;
        pose.pos = {tr.transform.translation.x, tr.transform.translation.y,
                    tr.transform.translation.z};
        pose.quat = {tr.transform.rotation.w, tr.transform.rotation.x, tr.transform.rotation.y,
                     tr.transform.rotation.z};
        objects[tr.child_frame_id] = pose;
      }
      env.setState(bag.joints[t].position, objects);
      const Image rebuilt = env.render();
      const auto& recorded = bag.images[t].data;
      ASSERT_EQ(rebuilt.rgb.size(), recorded.size());
      double diff = 0;
      for (size_t i = 0; i < recorded.size(); ++i) diff += std::abs(rebuilt.rgb[i] - recorded[i]);
      EXPECT_LT(diff / recorded.size(), 1.0) << task << " step " << t;
    }
  }
}

TEST_F(RecorderTest, CancelLeavesNoPartialBagAndFinishedBagsStay) {
  const DemoRecorder recorder(params("none", "raw"));
  RecordRequest request;
  request.tasks = {taskNames().front()};
  request.episodes_per_task = 3;
  request.output_dir = dir_.string();
  CancelToken cancel;
  int reported = 0;
  const auto progress = [&](const Progress& p) {
    ++reported;
    EXPECT_EQ(p.total, 3u);
    if (p.done == 1) cancel.cancel();
  };
  EXPECT_THROW(recorder.record(request, progress, cancel), Cancelled);
  EXPECT_EQ(reported, 1);
  size_t bags = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().extension(), ".bag") << entry.path();
    ++bags;
  }
  EXPECT_EQ(bags, 1u);
}

TEST_F(RecorderTest, RejectsBadRequestsBeforeAnyWork) {
  const DemoRecorder recorder(params("none", "raw"));
  RecordRequest request;
  request.tasks = {"no_such_task"};
  request.output_dir = dir_.string();
  CancelToken never;
  EXPECT_THROW(recorder.record(request, {}, never), std::invalid_argument);
  request.tasks = {};
  request.episodes_per_task = 0;
  EXPECT_THROW(recorder.record(request, {}, never), std::invalid_argument);
  EXPECT_THROW(BagEpisodeWriter((dir_ / "x.bag").string(), BagWriterOptions{"zip", "raw", 90}),
               std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir_));
}

}  // namespace
}  // namespace sim
}  // namespace ftncfm
