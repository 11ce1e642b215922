// Test helper: reads one recorded episode bag back into plain structs.
#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <map>
#include <string>
#include <vector>

#include "ftncfm_core/bag_layout.h"

struct RecordedBag {
  std::map<std::string, std::string> types;  // topic -> datatype
  std::map<std::string, size_t> counts;      // topic -> messages
  std::vector<sensor_msgs::Image> images;
  std::vector<sensor_msgs::CompressedImage> compressed;
  std::vector<sensor_msgs::JointState> joints;
  std::vector<tf2_msgs::TFMessage> tf;
  std::vector<sensor_msgs::Joy> actions;
  std::vector<std::string> markers;
  std::string scene_spec, instruction, task;
  sensor_msgs::CameraInfo camera_info;
};

inline RecordedBag readRecordedBag(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  RecordedBag out;
  for (const rosbag::ConnectionInfo* c : view.getConnections()) out.types[c->topic] = c->datatype;
  for (const rosbag::MessageInstance& m : view) {
    ++out.counts[m.getTopic()];
    const std::string& topic = m.getTopic();
    if (auto img = m.instantiate<sensor_msgs::Image>()) out.images.push_back(*img);
    if (auto img = m.instantiate<sensor_msgs::CompressedImage>()) out.compressed.push_back(*img);
    if (auto js = m.instantiate<sensor_msgs::JointState>()) out.joints.push_back(*js);
    if (auto tf = m.instantiate<tf2_msgs::TFMessage>()) out.tf.push_back(*tf);
    if (auto joy = m.instantiate<sensor_msgs::Joy>()) out.actions.push_back(*joy);
    if (auto info = m.instantiate<sensor_msgs::CameraInfo>()) out.camera_info = *info;
    if (auto s = m.instantiate<std_msgs::String>()) {
      if (topic == ftncfm::bag_layout::kEpisodeTopic) out.markers.push_back(s->data);
      if (topic == ftncfm::bag_layout::kSceneSpecTopic) out.scene_spec = s->data;
      if (topic == ftncfm::bag_layout::kInstructionTopic) out.instruction = s->data;
      if (topic == ftncfm::bag_layout::kTaskTopic) out.task = s->data;
    }
  }
  return out;
}
