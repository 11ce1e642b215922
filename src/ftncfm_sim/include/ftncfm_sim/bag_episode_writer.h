// Writes recorded episodes as standard ROS 1 bags (topics documented in docs/interfaces.md):
// camera image (raw rgb8 or CompressedImage), CameraInfo, JointState, end-effector pose, the commanded
// action, instruction, task, latched scene spec, object poses on /tf and /episode markers.
// The bag is written to "<path>.partial" and renamed on close(), so a failed or cancelled recording
// never leaves a half-written bag under the final name.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ftncfm_sim/renderer.h"
#include "ftncfm_sim/sim_env.h"
#include "ftncfm_core/sample.h"

namespace rosbag {
class Bag;
}

namespace ftncfm {
namespace sim {

struct BagWriterOptions {
  std::string compression = "none";  // "none", "lz4" or "bz2" (rosbag chunk compression)
  std::string image_format = "raw";  // "raw" (sensor_msgs/Image rgb8), "jpeg" or "png" (CompressedImage)
  int jpeg_quality = 95;
};

struct EpisodeHeader {
  uint32_t index = 0;          // episode index within the bag
  std::string task;
  std::string instruction;
  std::string scene_spec_json;
  CameraIntrinsics camera;
};

struct RecordedStep {
  double time = 0.0;  // seconds since episode start
  Image image;
  std::vector<std::string> joint_names;
  std::vector<double> joint_positions;
  std::vector<double> joint_velocities;
  Pose end_effector;
  std::vector<std::pair<std::string, Pose>> objects;
  std::vector<float> action;  // [vx, vy, vz, gripper]
};

class BagEpisodeWriter {
 public:
  // Validates options (throws std::invalid_argument) and opens "<path>.partial" for writing.
  BagEpisodeWriter(const std::string& path, const BagWriterOptions& options);
  ~BagEpisodeWriter();  // removes the partial file unless close() succeeded
  BagEpisodeWriter(const BagEpisodeWriter&) = delete;
  BagEpisodeWriter& operator=(const BagEpisodeWriter&) = delete;

  void beginEpisode(const EpisodeHeader& header);
  void writeStep(const RecordedStep& step);
  void endEpisode(bool success);
  // Closes the bag and renames it to its final path.
  void close();

  // Stamp of the first message of the bag; episode k starts kEpisodeGap seconds after episode k-1 ends.
  static constexpr double kStartTime = 1.0;
  static constexpr double kEpisodeGap = 5.0;

 private:
  double stamp(double t) const { return episode_start_ + t; }

  std::string path_;
  BagWriterOptions options_;
  std::unique_ptr<rosbag::Bag> bag_;
  EpisodeHeader episode_;
  double episode_start_ = kStartTime;
  double last_time_ = 0.0;
  bool in_episode_ = false;
  bool closed_ = false;
};

}  // namespace sim
}  // namespace ftncfm
