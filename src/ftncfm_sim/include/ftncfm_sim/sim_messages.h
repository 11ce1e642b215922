// The ROS messages of the benchmark's topics (docs/interfaces.md, "Recorded bags"), made in one
// place: the bag recorder writes them and sim_node publishes them live, so a closed-loop run over
// ROS shows a policy exactly the messages it was trained from.
#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <string>
#include <utility>
#include <vector>

#include "ftncfm_sim/renderer.h"
#include "ftncfm_sim/sim_env.h"

namespace ftncfm {
namespace sim {

constexpr const char* kWorldFrame = "world";    // poses, actions and /tf parents
constexpr const char* kCameraFrame = "camera";  // image and camera info

std_msgs::String textMessage(const std::string& text);
geometry_msgs::Pose poseMessage(const Pose& pose);
// Pinhole model of the rendered camera (no distortion), in kCameraFrame.
sensor_msgs::CameraInfo cameraInfoMessage(const CameraIntrinsics& camera, const ros::Time& stamp);
sensor_msgs::JointState jointStateMessage(const std::vector<std::string>& names,
                                          const std::vector<double>& positions,
                                          const std::vector<double>& velocities,
                                          const ros::Time& stamp);
geometry_msgs::PoseStamped endEffectorMessage(const Pose& pose, const ros::Time& stamp);
// The commanded action [vx, vy, vz, gripper] as the recorder's /action (axes, kWorldFrame).
sensor_msgs::Joy actionMessage(const std::vector<float>& action, const ros::Time& stamp);
// One transform world -> object per object, child frame = the object's name.
tf2_msgs::TFMessage objectTransformsMessage(
    const std::vector<std::pair<std::string, Pose>>& objects, const ros::Time& stamp);

}  // namespace sim
}  // namespace ftncfm
