#include "ftncfm_sim/bag_episode_writer.h"

#include "ftncfm_core/bag_layout.h"
#include "ftncfm_sim/sim_messages.h"

#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace ftncfm {
namespace sim {
namespace {

// Connection header that makes `rosbag play` re-publish the topic latched. rosbag takes a given
// header as the whole connection header, so it must carry the type fields too.
boost::shared_ptr<ros::M_string> latchedStringHeader() {
  auto header = boost::make_shared<ros::M_string>();
  (*header)["type"] = ros::message_traits::datatype<std_msgs::String>();
  (*header)["md5sum"] = ros::message_traits::md5sum<std_msgs::String>();
  (*header)["message_definition"] = ros::message_traits::definition<std_msgs::String>();
  (*header)["callerid"] = "/ftncfm_record";
  (*header)["latching"] = "1";
  return header;
}

}  // namespace

BagEpisodeWriter::BagEpisodeWriter(const std::string& path, const BagWriterOptions& options)
    : path_(path), options_(options), bag_(std::make_unique<rosbag::Bag>()) {
  rosbag::compression::CompressionType compression;
  if (options.compression == "none") {
    compression = rosbag::compression::Uncompressed;
  } else if (options.compression == "lz4") {
    compression = rosbag::compression::LZ4;
  } else if (options.compression == "bz2") {
    compression = rosbag::compression::BZ2;
  } else {
    throw std::invalid_argument("unknown bag compression '" + options.compression +
                                "' (expected none, lz4 or bz2)");
  }
  if (options.image_format != "raw" && options.image_format != "jpeg" &&
      options.image_format != "png") {
    throw std::invalid_argument("unknown image format '" + options.image_format +
                                "' (expected raw, jpeg or png)");
  }
  try {
    bag_->open(path_ + ".partial", rosbag::bagmode::Write);
  } catch (const rosbag::BagException& err) {
    throw std::runtime_error("cannot write bag " + path_ + ": " + err.what());
  }
  bag_->setCompression(compression);
}

BagEpisodeWriter::~BagEpisodeWriter() {
  if (!closed_) {
    try {
      bag_->close();
    } catch (...) {
    }
    std::remove((path_ + ".partial").c_str());
  }
}

void BagEpisodeWriter::beginEpisode(const EpisodeHeader& header) {
  if (in_episode_) throw std::logic_error("beginEpisode called twice without endEpisode");
  episode_ = header;
  in_episode_ = true;
  last_time_ = 0.0;
  const ros::Time t(stamp(0.0));
  bag_->write(bag_layout::kEpisodeTopic, t,
              textMessage(bag_layout::episodeStartMarker(header.index)));
  bag_->write(bag_layout::kTaskTopic, t, textMessage(header.task), latchedStringHeader());
  bag_->write(bag_layout::kInstructionTopic, t, textMessage(header.instruction),
              latchedStringHeader());
  bag_->write(bag_layout::kSceneSpecTopic, t, textMessage(header.scene_spec_json),
              latchedStringHeader());
}

void BagEpisodeWriter::writeStep(const RecordedStep& step) {
  if (!in_episode_) throw std::logic_error("writeStep outside an episode");
  const ros::Time t(stamp(step.time));
  last_time_ = step.time;

  std_msgs::Header header;
  header.stamp = t;
  header.frame_id = kCameraFrame;
  const Image& image = step.image;
  if (options_.image_format == "raw") {
    sensor_msgs::Image msg;
    msg.header = header;
    msg.width = image.width;
    msg.height = image.height;
    msg.encoding = "rgb8";
    msg.step = image.width * 3;
    msg.data = image.rgb;
    bag_->write(bag_layout::kImageTopic, t, msg);
  } else {
    cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    sensor_msgs::CompressedImage msg;
    msg.header = header;
    std::vector<int> params;
    if (options_.image_format == "jpeg") params = {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality};
    cv::imencode(options_.image_format == "jpeg" ? ".jpg" : ".png", bgr, msg.data, params);
    msg.format = "rgb8; " + options_.image_format + " compressed bgr8";
    bag_->write(bag_layout::kCompressedImageTopic, t, msg);
  }

  bag_->write(bag_layout::kCameraInfoTopic, t, cameraInfoMessage(episode_.camera, t));
  bag_->write(bag_layout::kJointStatesTopic, t,
              jointStateMessage(step.joint_names, step.joint_positions, step.joint_velocities, t));
  bag_->write(bag_layout::kEndEffectorPoseTopic, t, endEffectorMessage(step.end_effector, t));
  bag_->write(bag_layout::kActionTopic, t, actionMessage(step.action, t));
  bag_->write(bag_layout::kTfTopic, t, objectTransformsMessage(step.objects, t));
}

void BagEpisodeWriter::endEpisode(bool success) {
  if (!in_episode_) throw std::logic_error("endEpisode outside an episode");
  bag_->write(bag_layout::kEpisodeTopic, ros::Time(stamp(last_time_)),
              textMessage(bag_layout::episodeEndMarker(episode_.index, success)));
  in_episode_ = false;
  episode_start_ = stamp(last_time_) + kEpisodeGap;
}

void BagEpisodeWriter::close() {
  if (in_episode_) throw std::logic_error("close called inside an episode");
  bag_->close();
  if (std::rename((path_ + ".partial").c_str(), path_.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + path_ + ".partial to " + path_);
  }
  closed_ = true;
}

}  // namespace sim
}  // namespace ftncfm
