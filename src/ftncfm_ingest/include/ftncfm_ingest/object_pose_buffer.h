// Object poses recorded on /tf, looked up at an episode's step times (stage 2 rebuilds a step's
// scene from them). A tf2::BufferCore per episode does the bookkeeping and the interpolation
// between stamps (linear in position, slerp in orientation), as tf2 does it for every ROS user.
// ROS-free interface (tf2 inside).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftncfm_core/sample.h"

namespace ftncfm::ingest {

// A pose that cannot be looked up at a step time (a frame not yet or no longer recorded there);
// time_ns says which step, so the caller can name it.
class PoseLookupError : public std::invalid_argument {
 public:
  PoseLookupError(int64_t time_ns, const std::string& problem)
      : std::invalid_argument(problem), time_ns_(time_ns) {}
  int64_t timeNs() const { return time_ns_; }

 private:
  int64_t time_ns_;
};

class ObjectPoseBuffer {
 public:
  // The objects are the child frames of world_frame. Frame ids are compared without a leading '/'
  // (tf1 recordings have one, tf2 refuses it). Throws std::invalid_argument on an empty frame.
  explicit ObjectPoseBuffer(const std::string& world_frame);
  ~ObjectPoseBuffer();
  ObjectPoseBuffer(ObjectPoseBuffer&&) noexcept;
  ObjectPoseBuffer& operator=(ObjectPoseBuffer&&) noexcept;

  // One transform of a tf2_msgs/TFMessage: the child's pose in the parent frame at stamp_ns;
  // quat is (w, x, y, z). Transforms may come in any time order. Throws std::invalid_argument on
  // an empty or equal frame pair, a non-finite value, or a transform tf2 refuses (a quaternion
  // far from unit length).
  void add(const std::string& parent, const std::string& child, int64_t stamp_ns,
           const std::array<double, 3>& pos, const std::array<double, 4>& quat);

  // Every child frame of the world frame seen so far (an object), sorted by name.
  std::vector<std::string> objects() const;

  // The pose of every object in the world frame at t_ns, sorted by name. A time before an
  // object's first or after its last stamp by at most tolerance_ns takes that end's pose (as the
  // joint streams do at the ends); further out, or for an object not connected to the world
  // frame at t_ns, throws PoseLookupError with tf2's reason.
  std::vector<ObjectPose> posesAt(int64_t t_ns, int64_t tolerance_ns) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftncfm::ingest
