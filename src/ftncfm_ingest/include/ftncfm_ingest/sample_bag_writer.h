// Samples (ftncfm::Sample, any source: a coreset, a selection of recorded samples) as a ROS 1 bag
// in the project's recorded layout (ftncfm_core/bag_layout.h, docs/interfaces.md "Recorded
// bags"), so ingest reads it like a recording: one one-step episode per sample between
// "start k" / "end k success" markers on /episode, with the task and instruction latched on /task
// and /instruction, the image as sensor_msgs/Image rgb8 on /camera/image_raw, the state as
// sensor_msgs/JointState on /joint_states and the action as sensor_msgs/Joy on /action, all stamped
// at the episode's time. No camera_info, ee_pose, tf or scene spec (a sample does not carry them),
// so the episodes are not rebuildable. Read it back with segmentation = markers. ROS-free
// interface (rosbag inside).
#pragma once

#include <string>
#include <vector>

#include "ftncfm_core/sample.h"

namespace ftncfm::ingest {

struct SampleBagOptions {
  double start_s = 1.0;              // stamp of episode 0
  double episode_gap_s = 1.0;        // episode k is stamped start_s + k * episode_gap_s
  std::string compression = "none";  // "none", "lz4" or "bz2"
  std::string callerid = "/ftncfm";  // the latched topics' publisher in the connection header
};

// Writes samples[k] as episode k (its task, instruction, image, state and action; the id is not
// written: ingest names it "<bag basename>/k/0"). state_names name the state entries (the
// JointState names). Written to "<path>.partial<pid>" beside path and renamed over it, so path
// holds the old bag or the whole new one. Throws std::invalid_argument on an empty set, an empty
// task or instruction, a state of another length than state_names, or an image whose buffer does
// not match its size (nothing is written then); std::runtime_error when the file cannot be
// written (the temporary is removed).
void writeSampleBag(const std::string& path, const std::vector<Sample>& samples,
                    const std::vector<std::string>& state_names,
                    const SampleBagOptions& options = {});

}  // namespace ftncfm::ingest
