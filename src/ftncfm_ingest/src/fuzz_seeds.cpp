#include <ros/serialization.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/Float32MultiArray.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2_msgs/TFMessage.h>

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "decode_fuzz.h"
#include "ftncfm_ingest/synthetic_bag.h"

namespace ftncfm::ingest {
namespace {

template <typename M>
std::vector<uint8_t> input(uint8_t kind, const M& msg) {
  std::vector<uint8_t> bytes(1 + ros::serialization::serializationLength(msg));
  bytes[0] = kind;
  ros::serialization::OStream out(bytes.data() + 1, static_cast<uint32_t>(bytes.size() - 1));
  ros::serialization::serialize(out, msg);
  return bytes;
}

std::vector<uint8_t> anyType(const std::string& datatype, const std::string& path,
                             const std::string& definition, const std::vector<uint8_t>& bytes) {
  const std::string head = datatype + "\n" + path + "\n" + definition;
  std::vector<uint8_t> out(head.begin(), head.end());
  out.insert(out.begin(), uint8_t{7});
  out.push_back(0);
  out.insert(out.end(), bytes.begin(), bytes.end());
  return out;
}

}  // namespace

std::vector<std::vector<uint8_t>> fuzzSeedInputs() {
  std::vector<std::vector<uint8_t>> seeds;
  sensor_msgs::Image image;
  image.header.frame_id = "camera";
  image.encoding = "rgb8";
  image.width = 2;
  image.height = 2;
  image.step = 6;
  image.data.assign(12, 100);
  seeds.push_back(input(0, image));
  image.encoding = "mono16";
  image.step = 4;
  image.data.assign(8, 7);
  seeds.push_back(input(0, image));

  sensor_msgs::CompressedImage compressed;
  compressed.format = "rgb8; png compressed bgr8";
  if (!cv::imencode(".png", cv::Mat(3, 4, CV_8UC3, cv::Scalar(10, 20, 30)), compressed.data)) {
    throw std::runtime_error("fuzz seeds: cv::imencode failed");
  }
  seeds.push_back(input(1, compressed));
  compressed.format = "rgb8; jpeg compressed bgr8";
  if (!cv::imencode(".jpg", cv::Mat(8, 8, CV_8UC3, cv::Scalar(10, 20, 30)), compressed.data)) {
    throw std::runtime_error("fuzz seeds: cv::imencode failed");
  }
  seeds.push_back(input(1, compressed));

  sensor_msgs::JointState js;
  js.name = {"shoulder", "elbow"};
  js.position = {0.1, 0.2};
  js.velocity = {0.0, 0.0};
  seeds.push_back(input(2, js));
  sensor_msgs::Joy joy;
  joy.axes = {0.1f, -0.2f, 0.5f, 1.0f};
  joy.buttons = {0, 1};
  seeds.push_back(input(3, joy));
  std_msgs::Float32MultiArray f32;
  f32.layout.dim.resize(1);
  f32.layout.dim[0].label = "axes";
  f32.layout.dim[0].size = 3;
  f32.data = {1.f, 2.f, 3.f};
  seeds.push_back(input(4, f32));
  std_msgs::Float64MultiArray f64;
  f64.data = {1.0, 2.0};
  seeds.push_back(input(5, f64));
  tf2_msgs::TFMessage tf;
  tf.transforms.resize(1);
  tf.transforms[0].header.frame_id = "world";
  tf.transforms[0].child_frame_id = "cube";
  tf.transforms[0].transform.rotation.w = 1.0;
  seeds.push_back(input(6, tf));

  ControllerState state;
  state.stamp_s = 2.5;
  state.joint_names = {"a", "b"};
  state.actual = {0.1, 0.2};
  state.desired = {0.3, 0.4};
  seeds.push_back(anyType(kControllerStateType, "actual.positions", controllerStateDefinition(),
                          serializeControllerState(state)));
  seeds.push_back(anyType(kControllerStateType, "desired", controllerStateDefinition(),
                          serializeControllerState(state)));
  return seeds;
}

}  // namespace ftncfm::ingest
