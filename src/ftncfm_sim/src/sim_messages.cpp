#include "ftncfm_sim/sim_messages.h"

namespace ftncfm {
namespace sim {

std_msgs::String textMessage(const std::string& text) {
  std_msgs::String msg;
  msg.data = text;
  return msg;
}

geometry_msgs::Pose poseMessage(const Pose& p) {
  geometry_msgs::Pose pose;
  pose.position.x = p.pos[0];
  pose.position.y = p.pos[1];
  pose.position.z = p.pos[2];
  pose.orientation.w = p.quat[0];
  pose.orientation.x = p.quat[1];
  pose.orientation.y = p.quat[2];
  pose.orientation.z = p.quat[3];
  return pose;
}

sensor_msgs::CameraInfo cameraInfoMessage(const CameraIntrinsics& cam, const ros::Time& stamp) {
  sensor_msgs::CameraInfo info;
  info.header.stamp = stamp;
  info.header.frame_id = kCameraFrame;
  info.width = cam.width;
  info.height = cam.height;
  info.distortion_model = "plumb_bob";
  info.D = {0, 0, 0, 0, 0};
  info.K = {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {cam.fx, 0, cam.cx, 0, 0, cam.fy, cam.cy, 0, 0, 0, 1, 0};
  return info;
}

sensor_msgs::JointState jointStateMessage(const std::vector<std::string>& names,
                                          const std::vector<double>& positions,
                                          const std::vector<double>& velocities,
                                          const ros::Time& stamp) {
  sensor_msgs::JointState joints;
  joints.header.stamp = stamp;
  joints.name = names;
  joints.position = positions;
  joints.velocity = velocities;
  return joints;
}

geometry_msgs::PoseStamped endEffectorMessage(const Pose& pose, const ros::Time& stamp) {
  geometry_msgs::PoseStamped ee;
  ee.header.stamp = stamp;
  ee.header.frame_id = kWorldFrame;
  ee.pose = poseMessage(pose);
  return ee;
}

sensor_msgs::Joy actionMessage(const std::vector<float>& action, const ros::Time& stamp) {
  sensor_msgs::Joy msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = kWorldFrame;
  msg.axes = action;
  return msg;
}

tf2_msgs::TFMessage objectTransformsMessage(
    const std::vector<std::pair<std::string, Pose>>& objects, const ros::Time& stamp) {
  tf2_msgs::TFMessage tf;
  for (const auto& [name, pose] : objects) {
    geometry_msgs::TransformStamped tr;
    tr.header.stamp = stamp;
    tr.header.frame_id = kWorldFrame;
    tr.child_frame_id = name;
    tr.transform.translation.x = pose.pos[0];
    tr.transform.translation.y = pose.pos[1];
    tr.transform.translation.z = pose.pos[2];
    tr.transform.rotation = poseMessage(pose).orientation;
    tf.transforms.push_back(tr);
  }
  return tf;
}

}  // namespace sim
}  // namespace ftncfm
