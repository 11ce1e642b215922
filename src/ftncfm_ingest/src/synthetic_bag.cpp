#include "ftncfm_ingest/synthetic_bag.h"

#include "ftncfm_core/bag_layout.h"
#include "serialized_bounds.h"

#include <geometry_msgs/TwistStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <topic_tools/shape_shifter.h>

#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace ftncfm::ingest {

double syntheticJoint(size_t joint, uint32_t step) {
  return 0.1 * static_cast<double>(joint + 1) + 0.01 * static_cast<double>((joint + 1) * step);
}

std::vector<float> syntheticAction(uint32_t step) {
  return {0.01f * step, -0.02f * step, 0.5f, step % 2 ? 1.0f : -1.0f};
}

void syntheticColor(uint32_t step, uint8_t rgb[3]) {
  rgb[0] = static_cast<uint8_t>(40 + (step * 20) % 200);
  rgb[1] = 120;
  rgb[2] = static_cast<uint8_t>(220 - (step * 10) % 200);
}

ObjectPose syntheticObjectPose(const std::string& name, size_t object, uint32_t step) {
  ObjectPose pose;
  pose.name = name;
  const double k = static_cast<double>(step), o = static_cast<double>(object);
  pose.pos = {0.1 * (o + 1) + 0.01 * k, -0.02 * k, 0.05 * o};
  const double yaw = 0.3 * o + 0.1 * k;
  pose.quat = {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
  return pose;
}

struct SyntheticBagWriter::Impl {
  rosbag::Bag bag;
};

SyntheticBagWriter::SyntheticBagWriter(const std::string& path, const std::string& compression)
    : impl_(std::make_unique<Impl>()) {
  impl_->bag.open(path, rosbag::bagmode::Write);
  if (compression == "bz2") {
    impl_->bag.setCompression(rosbag::compression::BZ2);
  } else if (compression == "lz4") {
    impl_->bag.setCompression(rosbag::compression::LZ4);
  } else if (compression != "none") {
    throw std::invalid_argument("unknown bag compression '" + compression + "'");
  }
}

SyntheticBagWriter::~SyntheticBagWriter() { close(); }

void SyntheticBagWriter::close() {
  if (impl_->bag.isOpen()) impl_->bag.close();
}

uint64_t SyntheticBagWriter::bytes() const { return impl_->bag.getSize(); }

void SyntheticBagWriter::writeString(const std::string& topic, double t, const std::string& text) {
  std_msgs::String msg;
  msg.data = text;
  impl_->bag.write(topic, ros::Time(t), msg);
}

namespace {

// A uniform image of the step's color, in the layout of `encoding`.
cv::Mat bgrImage(const SyntheticEpisode& e, uint32_t step) {
  uint8_t rgb[3];
  syntheticColor(step, rgb);
  return cv::Mat(e.height, e.width, CV_8UC3, cv::Scalar(rgb[2], rgb[1], rgb[0]));
}

sensor_msgs::Image rawImage(const SyntheticEpisode& e, uint32_t step) {
  const cv::Mat bgr = bgrImage(e, step);
  cv::Mat out;
  if (e.encoding == "rgb8" || e.encoding == "yuv422") {
    cv::cvtColor(bgr, out, cv::COLOR_BGR2RGB);
  } else if (e.encoding == "bgr8") {
    out = bgr;
  } else if (e.encoding == "mono8") {
    cv::cvtColor(bgr, out, cv::COLOR_BGR2GRAY);
  } else {
    throw std::invalid_argument("synthetic bags cannot write encoding " + e.encoding);
  }
  sensor_msgs::Image msg;
  msg.width = static_cast<uint32_t>(e.width);
  msg.height = static_cast<uint32_t>(e.height);
  msg.encoding = e.encoding;
  msg.step = static_cast<uint32_t>(e.width * out.channels());
  msg.data.assign(out.data, out.data + out.total() * out.elemSize());
  return msg;
}

sensor_msgs::CompressedImage compressedImage(const SyntheticEpisode& e, uint32_t step) {
  const std::string& format = e.compressed_format;
  const bool png = format.find("png") != std::string::npos;
  cv::Mat file = bgrImage(e, step);  // "compressed bgr8": normal colors in the file
  if (format.find("compressed rgb8") != std::string::npos)
    cv::cvtColor(file, file, cv::COLOR_BGR2RGB);
  if (format.rfind("mono8", 0) == 0) cv::cvtColor(file, file, cv::COLOR_BGR2GRAY);
  if (format.rfind("16UC1", 0) == 0) {  // a depth camera's PNG: millimetres, 16 bits
    cv::cvtColor(file, file, cv::COLOR_BGR2GRAY);
    file.convertTo(file, CV_16UC1, 10.0, 500.0);
  }
  sensor_msgs::CompressedImage msg;
  msg.format = format;
  if (!cv::imencode(png ? ".png" : ".jpg", file, msg.data)) {
    throw std::runtime_error("cv::imencode failed");
  }
  return msg;
}

geometry_msgs::TransformStamped transform(const std::string& parent, const ObjectPose& pose,
                                          const ros::Time& t) {
  geometry_msgs::TransformStamped tr;
  tr.header.stamp = t;
  tr.header.frame_id = parent;
  tr.child_frame_id = pose.name;
  tr.transform.translation.x = pose.pos[0];
  tr.transform.translation.y = pose.pos[1];
  tr.transform.translation.z = pose.pos[2];
  tr.transform.rotation.w = pose.quat[0];
  tr.transform.rotation.x = pose.quat[1];
  tr.transform.rotation.y = pose.quat[2];
  tr.transform.rotation.z = pose.quat[3];
  return tr;
}

// Any type's serialized bytes, written with its definition as its recorder would.
void writeBytes(rosbag::Bag& bag, const std::string& topic, const ros::Time& t,
                const std::string& datatype, const std::string& md5, const std::string& definition,
                std::vector<uint8_t> bytes) {
  topic_tools::ShapeShifter raw;
  raw.morph(md5, datatype, definition, "");
  ros::serialization::IStream in(bytes.data(), static_cast<uint32_t>(bytes.size()));
  raw.read(in);
  bag.write(topic, t, raw);
}

// The message's bytes as recorded, except the name array's count (right after the header), which
// claims 2^30 entries: what a damaged recording looks like to a decoder.
void writeWithCorruptNameCount(rosbag::Bag& bag, const std::string& topic, const ros::Time& t,
                               const sensor_msgs::JointState& js) {
  std::vector<uint8_t> bytes = serializedBytes(js);
  const size_t count_at = 4 + 8 + 4 + js.header.frame_id.size();  // seq, stamp, frame_id
  const uint32_t huge = 1u << 30;
  std::memcpy(bytes.data() + count_at, &huge, 4);
  writeBytes(bag, topic, t, ros::message_traits::DataType<sensor_msgs::JointState>::value(),
             ros::message_traits::MD5Sum<sensor_msgs::JointState>::value(),
             ros::message_traits::Definition<sensor_msgs::JointState>::value(), std::move(bytes));
}

template <typename T>
void append(std::vector<uint8_t>& out, T value) {
  const auto* p = reinterpret_cast<const uint8_t*>(&value);  // little-endian, as ROS 1 writes
  out.insert(out.end(), p, p + sizeof(T));
}

void appendPositions(std::vector<uint8_t>& out, const std::vector<double>& positions) {
  append<uint32_t>(out, static_cast<uint32_t>(positions.size()));  // positions
  for (double x : positions) append(out, x);
  for (int empty = 0; empty < 3; ++empty) append<uint32_t>(out, 0);  // velocities, accel., effort
  append<int32_t>(out, 0);                                           // time_from_start
  append<int32_t>(out, 0);
}

}  // namespace

const char* const kControllerStateType = "control_msgs/JointTrajectoryControllerState";

const std::string& controllerStateDefinition() {
  static const std::string text =
      std::string(
          "Header header\n"
          "string[] joint_names\n"
          "trajectory_msgs/JointTrajectoryPoint desired\n"
          "trajectory_msgs/JointTrajectoryPoint actual\n"
          "trajectory_msgs/JointTrajectoryPoint error  # Redundant, but useful\n"
          "\n"
          "================================================================================\n"
          "MSG: std_msgs/Header\n") +
      ros::message_traits::Definition<std_msgs::Header>::value() +
      "\n================================================================================\n"
      "MSG: trajectory_msgs/JointTrajectoryPoint\n"
      "# Each trajectory point specifies either positions[, velocities[, accelerations]]\n"
      "# or positions[, effort] for the trajectory to be executed.\n"
      "float64[] positions\n"
      "float64[] velocities\n"
      "float64[] accelerations\n"
      "float64[] effort\n"
      "duration time_from_start\n";
  return text;
}

std::vector<uint8_t> serializeControllerState(const ControllerState& state) {
  if (state.desired.size() != state.actual.size()) {
    throw std::invalid_argument("controller state: desired and actual differ in length");
  }
  std_msgs::Header header;
  header.stamp = ros::Time(state.stamp_s);
  header.frame_id = "base_link";
  std::vector<uint8_t> out = serializedBytes(header);
  append<uint32_t>(out, static_cast<uint32_t>(state.joint_names.size()));
  for (const auto& name : state.joint_names) {
    append<uint32_t>(out, static_cast<uint32_t>(name.size()));
    out.insert(out.end(), name.begin(), name.end());
  }
  std::vector<double> error(state.actual.size());
  for (size_t i = 0; i < error.size(); ++i) error[i] = state.desired[i] - state.actual[i];
  appendPositions(out, state.desired);
  appendPositions(out, state.actual);
  appendPositions(out, error);
  return out;
}

void SyntheticBagWriter::writeRaw(const std::string& topic, double t, const std::string& datatype,
                                  const std::string& md5, const std::string& definition,
                                  const std::vector<uint8_t>& bytes) {
  writeBytes(impl_->bag, topic, ros::Time(t), datatype, md5, definition, bytes);
}

void SyntheticBagWriter::write(const SyntheticEpisode& e) {
  if (!e.tf_objects.empty() && e.tf_every == 0) {
    throw std::invalid_argument("synthetic episode: tf_every must be at least 1");
  }
  rosbag::Bag& bag = impl_->bag;
  const ros::Time start(e.start_s);
  if (e.markers)
    writeString(bag_layout::kEpisodeTopic, e.start_s, bag_layout::episodeStartMarker(e.index));
  if (!e.instruction.empty()) writeString(bag_layout::kInstructionTopic, e.start_s, e.instruction);
  if (!e.task.empty()) writeString(bag_layout::kTaskTopic, e.start_s, e.task);
  if (!e.scene_spec.empty()) writeString(bag_layout::kSceneSpecTopic, e.start_s, e.scene_spec);
  for (uint32_t step = 0; step < e.steps; ++step) {
    const ros::Time t(e.start_s + step / e.rate_hz);
    const int s = static_cast<int>(step);
    std_msgs::Header header;
    header.stamp = t;
    header.frame_id = "camera";
    if (e.compressed_format.empty()) {
      sensor_msgs::Image image = rawImage(e, step);
      image.header = header;
      if (s == e.short_image_step) image.data.pop_back();
      if (s == e.unknown_encoding_step) image.encoding = "yuv422";
      bag.write(bag_layout::kImageTopic, t, image);
    } else {
      sensor_msgs::CompressedImage image = compressedImage(e, step);
      image.header = header;
      bag.write(bag_layout::kCompressedImageTopic, t, image);
    }
    size_t joint = 0;
    if (!e.controller_state_topic.empty()) {
      ControllerState state;
      state.stamp_s = t.toSec();
      state.joint_names = e.joint_topics.at(0).second;
      for (size_t j = 0; j < state.joint_names.size(); ++j) {
        state.actual.push_back(syntheticJoint(j, step));
        state.desired.push_back(state.actual.back() + 1.0);
      }
      writeBytes(bag, e.controller_state_topic, t, kControllerStateType,
                 "10817c60c2486ef6b33e97dcd87f4474", controllerStateDefinition(),
                 serializeControllerState(state));
    }
    for (const auto& [topic, names] : e.joint_topics) {
      if (!e.controller_state_topic.empty()) break;
      sensor_msgs::JointState js;
      js.header.stamp = s == e.backwards_stamp_step ? t - ros::Duration(0.5) : t;
      for (const auto& name : names) {
        js.name.push_back(name);
        js.position.push_back(s == e.nan_state_step ? std::numeric_limits<double>::quiet_NaN()
                                                    : syntheticJoint(joint, step));
        js.velocity.push_back(0.0);
        ++joint;
      }
      if (s == e.corrupt_length_step) {
        writeWithCorruptNameCount(bag, topic, t, js);
      } else {
        bag.write(topic, t, js);
      }
    }
    if (!e.tf_objects.empty() && step >= e.tf_first_step &&
        (step - e.tf_first_step) % e.tf_every == 0) {
      tf2_msgs::TFMessage tf;
      for (size_t o = 0; o < e.tf_objects.size(); ++o) {
        tf.transforms.push_back(
            transform("world", syntheticObjectPose(e.tf_objects[o], o, step), t));
      }
      if (!e.tf_nested_child.empty()) {
        ObjectPose offset;
        offset.name = e.tf_nested_child;
        offset.pos = {0.0, 0.0, 0.1};
        tf.transforms.push_back(transform(e.tf_objects.front(), offset, t));
      }
      bag.write(bag_layout::kTfTopic, t, tf);
    }
    if (e.action && e.twist_action) {
      const std::vector<float> a = syntheticAction(step);
      geometry_msgs::TwistStamped twist;
      twist.header = header;
      twist.twist.linear.x = a[0];
      twist.twist.linear.y = a[1];
      twist.twist.linear.z = a[2];
      twist.twist.angular.z = a[3];
      bag.write(bag_layout::kActionTopic, t, twist);
    } else if (e.action) {
      sensor_msgs::Joy joy;
      joy.header = header;
      joy.axes = syntheticAction(step);
      if (s == e.inf_action_step) joy.axes[1] = std::numeric_limits<float>::infinity();
      bag.write(bag_layout::kActionTopic, t, joy);
    }
  }
  if (e.markers && e.end_marker) {
    writeString(bag_layout::kEpisodeTopic, e.start_s + (e.steps - 1) / e.rate_hz,
                bag_layout::episodeEndMarker(e.index, e.success));
  }
}

std::vector<std::string> writeOneEpisodeBags(const std::string& folder, uint32_t count,
                                             SyntheticEpisode episode) {
  std::filesystem::create_directories(folder);
  std::vector<std::string> paths;
  for (uint32_t k = 0; k < count; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "episode%04u.bag", k);
    paths.push_back((std::filesystem::path(folder) / name).string());
    SyntheticBagWriter writer(paths.back());
    episode.index = k;
    writer.write(episode);
    writer.close();
  }
  return paths;
}

}  // namespace ftncfm::ingest
