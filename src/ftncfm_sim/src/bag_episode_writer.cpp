#include "ftncfm_sim/bag_episode_writer.h"

#include "ftncfm_core/bag_layout.h"

#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace ftncfm {
namespace sim {
namespace {

constexpr const char* kWorldFrame = "world";
constexpr const char* kCameraFrame = "camera";

geometry_msgs::Pose toPose(const Pose& p) {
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

std_msgs::String text(const std::string& s) {
  std_msgs::String msg;
  msg.data = s;
  return msg;
}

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
  bag_->write(bag_layout::kEpisodeTopic, t, text(bag_layout::episodeStartMarker(header.index)));
  bag_->write(bag_layout::kTaskTopic, t, text(header.task), latchedStringHeader());
  bag_->write(bag_layout::kInstructionTopic, t, text(header.instruction), latchedStringHeader());
  bag_->write(bag_layout::kSceneSpecTopic, t, text(header.scene_spec_json), latchedStringHeader());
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

  sensor_msgs::CameraInfo info;
  info.header = header;
  const CameraIntrinsics& cam = episode_.camera;
  info.width = cam.width;
  info.height = cam.height;
  info.distortion_model = "plumb_bob";
  info.D = {0, 0, 0, 0, 0};
  info.K = {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {cam.fx, 0, cam.cx, 0, 0, cam.fy, cam.cy, 0, 0, 0, 1, 0};
  bag_->write(bag_layout::kCameraInfoTopic, t, info);

  sensor_msgs::JointState joints;
  joints.header.stamp = t;
  joints.name = step.joint_names;
  joints.position = step.joint_positions;
  joints.velocity = step.joint_velocities;
  bag_->write(bag_layout::kJointStatesTopic, t, joints);

  geometry_msgs::PoseStamped ee;
  ee.header.stamp = t;
  ee.header.frame_id = kWorldFrame;
  ee.pose = toPose(step.end_effector);
  bag_->write(bag_layout::kEndEffectorPoseTopic, t, ee);

  sensor_msgs::Joy action;
  action.header.stamp = t;
  action.header.frame_id = kWorldFrame;
  action.axes = step.action;
  bag_->write(bag_layout::kActionTopic, t, action);

  tf2_msgs::TFMessage tf;
  for (const auto& [name, pose] : step.objects) {
    geometry_msgs::TransformStamped tr;
    tr.header.stamp = t;
    tr.header.frame_id = kWorldFrame;
    tr.child_frame_id = name;
    tr.transform.translation.x = pose.pos[0];
    tr.transform.translation.y = pose.pos[1];
    tr.transform.translation.z = pose.pos[2];
    tr.transform.rotation = toPose(pose).orientation;
    tf.transforms.push_back(tr);
  }
  bag_->write(bag_layout::kTfTopic, t, tf);
}

void BagEpisodeWriter::endEpisode(bool success) {
  if (!in_episode_) throw std::logic_error("endEpisode outside an episode");
  bag_->write(bag_layout::kEpisodeTopic, ros::Time(stamp(last_time_)),
              text(bag_layout::episodeEndMarker(episode_.index, success)));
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
