#include "ftncfm_ros/conversions.h"

namespace ftncfm_ros {

sensor_msgs::Image toRos(const ftncfm::Image& image, const ros::Time& stamp,
                         const std::string& frame_id) {
  sensor_msgs::Image msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame_id;
  msg.width = static_cast<uint32_t>(image.width);
  msg.height = static_cast<uint32_t>(image.height);
  msg.encoding = "rgb8";
  msg.is_bigendian = 0;
  msg.step = msg.width * 3;
  msg.data = image.rgb;
  return msg;
}

ftncfm_msgs::SampleId toRos(const ftncfm::SampleId& id) {
  ftncfm_msgs::SampleId msg;
  msg.bag = id.bag;
  msg.episode = id.episode;
  msg.step = id.step;
  return msg;
}

ftncfm::SampleId fromRos(const ftncfm_msgs::SampleId& msg) {
  return ftncfm::SampleId{msg.bag, msg.episode, msg.step};
}

ftncfm_msgs::Progress toRos(const ftncfm::Progress& progress) {
  ftncfm_msgs::Progress msg;
  msg.stage = progress.stage;
  msg.done = static_cast<uint32_t>(progress.done);
  msg.total = static_cast<uint32_t>(progress.total);
  msg.loss = static_cast<float>(progress.loss);
  msg.eta_seconds = static_cast<float>(progress.eta_seconds);
  return msg;
}

}  // namespace ftncfm_ros
