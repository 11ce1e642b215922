#include "ftncfm_ros/conversions.h"

#include <stdexcept>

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

ftncfm::Image fromRos(const sensor_msgs::Image& msg) {
  int channels = 0;
  if (msg.encoding == "rgb8" || msg.encoding == "bgr8") {
    channels = 3;
  } else if (msg.encoding == "mono8") {
    channels = 1;
  } else {
    throw std::invalid_argument("unsupported image encoding '" + msg.encoding +
                                "' (expected rgb8, bgr8 or mono8)");
  }
  if (msg.step < msg.width * channels ||
      msg.data.size() != static_cast<size_t>(msg.step) * msg.height) {
    throw std::invalid_argument("image data size " + std::to_string(msg.data.size()) +
                                " does not match " + std::to_string(msg.width) + "x" +
                                std::to_string(msg.height) + " " + msg.encoding);
  }
  ftncfm::Image image;
  image.width = static_cast<int>(msg.width);
  image.height = static_cast<int>(msg.height);
  image.rgb.resize(static_cast<size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    const uint8_t* row = &msg.data[static_cast<size_t>(y) * msg.step];
    for (int x = 0; x < image.width; ++x) {
      uint8_t* out = image.pixel(x, y);
      if (channels == 1) {
        out[0] = out[1] = out[2] = row[x];
      } else if (msg.encoding == "bgr8") {
        out[0] = row[3 * x + 2];
        out[1] = row[3 * x + 1];
        out[2] = row[3 * x];
      } else {
        out[0] = row[3 * x];
        out[1] = row[3 * x + 1];
        out[2] = row[3 * x + 2];
      }
    }
  }
  return image;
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
