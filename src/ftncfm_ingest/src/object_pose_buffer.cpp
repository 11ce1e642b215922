#include "ftncfm_ingest/object_pose_buffer.h"

#include <geometry_msgs/TransformStamped.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ftncfm::ingest {
namespace {

// An episode's /tf must stay whole: tf2 forgets data older than this before the newest stamp.
const ros::Duration kEpisodeCacheTime(7 * 24 * 3600);

std::string withoutLeadingSlash(const std::string& frame) {
  return frame.empty() || frame[0] != '/' ? frame : frame.substr(1);
}

ros::Time rosTime(int64_t t_ns) {
  // tf2 reads time 0 as "the latest data"; a step at 0 asks for the earliest instead.
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(std::max<int64_t>(t_ns, 1)));
  return t;
}

std::string seconds(int64_t t_ns) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6f s", static_cast<double>(t_ns) * 1e-9);
  return text;
}

}  // namespace

struct ObjectPoseBuffer::Impl {
  std::string world;
  tf2::BufferCore buffer{kEpisodeCacheTime};
  std::map<std::string, std::pair<int64_t, int64_t>> spans;  // object -> first, last stamp
};

ObjectPoseBuffer::ObjectPoseBuffer(const std::string& world_frame)
    : impl_(std::make_unique<Impl>()) {
  impl_->world = withoutLeadingSlash(world_frame);
  if (impl_->world.empty()) throw std::invalid_argument("object poses: the world frame is empty");
}

ObjectPoseBuffer::~ObjectPoseBuffer() = default;
ObjectPoseBuffer::ObjectPoseBuffer(ObjectPoseBuffer&&) noexcept = default;
ObjectPoseBuffer& ObjectPoseBuffer::operator=(ObjectPoseBuffer&&) noexcept = default;

void ObjectPoseBuffer::add(const std::string& parent, const std::string& child, int64_t stamp_ns,
                           const std::array<double, 3>& pos, const std::array<double, 4>& quat) {
  geometry_msgs::TransformStamped tr;
  tr.header.frame_id = withoutLeadingSlash(parent);
  tr.child_frame_id = withoutLeadingSlash(child);
  const std::string what = "transform '" + tr.header.frame_id + "' -> '" + tr.child_frame_id +
                           "' at " + seconds(stamp_ns);
  if (tr.header.frame_id.empty() || tr.child_frame_id.empty()) {
    throw std::invalid_argument(what + ": empty frame id");
  }
  if (tr.header.frame_id == tr.child_frame_id) {
    throw std::invalid_argument(what + ": a frame cannot be its own parent");
  }
  for (double v : pos)
    if (!std::isfinite(v)) throw std::invalid_argument(what + ": non-finite translation");
  for (double v : quat)
    if (!std::isfinite(v)) throw std::invalid_argument(what + ": non-finite rotation");
  tr.header.stamp = rosTime(stamp_ns);
  tr.transform.translation.x = pos[0];
  tr.transform.translation.y = pos[1];
  tr.transform.translation.z = pos[2];
  tr.transform.rotation.w = quat[0];
  tr.transform.rotation.x = quat[1];
  tr.transform.rotation.y = quat[2];
  tr.transform.rotation.z = quat[3];
  if (!impl_->buffer.setTransform(tr, "ftncfm_ingest")) {
    throw std::invalid_argument(what + ": refused by tf2 (a quaternion far from unit length?)");
  }
  if (tr.header.frame_id != impl_->world) return;
  auto [it, added] = impl_->spans.try_emplace(tr.child_frame_id, stamp_ns, stamp_ns);
  if (!added) {
    it->second.first = std::min(it->second.first, stamp_ns);
    it->second.second = std::max(it->second.second, stamp_ns);
  }
}

std::vector<std::string> ObjectPoseBuffer::objects() const {
  std::vector<std::string> names;
  for (const auto& [name, span] : impl_->spans) names.push_back(name);
  return names;  // std::map: sorted
}

std::vector<ObjectPose> ObjectPoseBuffer::posesAt(int64_t t_ns, int64_t tolerance_ns) const {
  std::vector<ObjectPose> poses;
  for (const auto& [name, span] : impl_->spans) {
    int64_t at = t_ns;
    const int64_t clamped = std::clamp(t_ns, span.first, span.second);
    if (std::llabs(clamped - t_ns) <= tolerance_ns) at = clamped;
    geometry_msgs::TransformStamped tr;
    try {
      tr = impl_->buffer.lookupTransform(impl_->world, name, rosTime(at));
    } catch (const tf2::TransformException& e) {
      throw PoseLookupError(t_ns, "no pose of '" + name + "' in frame '" + impl_->world + "' at " +
                                      seconds(t_ns) + " (recorded from " + seconds(span.first) +
                                      " to " + seconds(span.second) + "): " + e.what());
    }
    ObjectPose pose;
    pose.name = name;
    pose.pos = {tr.transform.translation.x, tr.transform.translation.y, tr.transform.translation.z};
    pose.quat = {tr.transform.rotation.w, tr.transform.rotation.x, tr.transform.rotation.y,
                 tr.transform.rotation.z};
    poses.push_back(std::move(pose));
  }
  return poses;
}

}  // namespace ftncfm::ingest
