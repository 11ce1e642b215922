// Conversions between ftncfm's ROS-free types and their ROS messages.
#pragma once

#include <ftncfm_msgs/Progress.h>
#include <ftncfm_msgs/SampleId.h>
#include <sensor_msgs/Image.h>

#include "ftncfm_core/progress.h"
#include "ftncfm_core/sample.h"

namespace ftncfm_ros {

sensor_msgs::Image toRos(const ftncfm::Image& image, const ros::Time& stamp,
                         const std::string& frame_id);
// Decoding sensor_msgs/Image (all encodings, with located errors) is ingest's job:
// ftncfm_influence/image_decode.h.

ftncfm_msgs::SampleId toRos(const ftncfm::SampleId& id);
ftncfm::SampleId fromRos(const ftncfm_msgs::SampleId& msg);

ftncfm_msgs::Progress toRos(const ftncfm::Progress& progress);

}  // namespace ftncfm_ros
