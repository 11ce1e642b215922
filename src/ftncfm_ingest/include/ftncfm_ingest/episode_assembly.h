// One episode's decoded streams and their synchronization into samples at the action rate.
// ROS-free: bag reading fills EpisodeStreams, assembleEpisode() makes the samples.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ftncfm_core/sample.h"
#include "ftncfm_ingest/ingest_params.h"
#include "ftncfm_ingest/object_pose_buffer.h"
#include "ftncfm_ingest/stream_sync.h"

namespace ftncfm::ingest {

struct EpisodeStreams {
  std::vector<int64_t> image_times;  // ns, ascending
  std::vector<Image> images;         // already resized
  std::map<std::string, ScalarSeries> joints;
  // Joints in a deterministic order: by the index of their JointState topic in the parameters,
  // then by their place in its first message (receive order at equal times is arbitrary).
  std::vector<std::string> joint_order;
  std::map<std::string, std::pair<size_t, size_t>> joint_rank;  // joint -> (topic, position)
  std::vector<int64_t> action_times;                            // ns, ascending
  std::vector<std::vector<float>> actions;
  // Set when the bag records object poses (the tf topic): each sample then gets its SceneState.
  std::optional<ObjectPoseBuffer> object_poses;
};

struct StepGrid {
  double rate_hz = 10.0;
  StateSync state_sync = StateSync::kLinear;
  double tolerance_s = 0.05;
  std::vector<std::string> state_joints;  // the sample state, in this order
  bool derive_actions = false;            // action = (s_{k+1} - s_k) * rate over action_joints
  std::vector<std::string> action_joints;
};

struct AssembledEpisode {
  // id.step = grid index; task/instruction/ids left to the caller. With object poses, each
  // sample's scene_state holds them and the state joints in double precision.
  std::vector<Sample> samples;
  size_t steps_unsynced = 0;    // grid steps where a stream had nothing within tolerance
};

// Grid: t_k = t_0 + k / rate from the first action (or, deriving, from the first time every
// state joint has data) to the last one. Throws std::invalid_argument (a missing joint, no
// actions, no state), PoseLookupError (an object pose missing at a step's time).
AssembledEpisode assembleEpisode(EpisodeStreams& streams, const StepGrid& grid);

}  // namespace ftncfm::ingest
