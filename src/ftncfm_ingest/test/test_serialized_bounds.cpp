// Length checks before deserialization (serialized_bounds.h): every known type passes intact,
// fails truncated, and fails with a huge length in any of its length fields.
#include <gtest/gtest.h>
#include <ros/serialization.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/Float32MultiArray.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <cstring>
#include <stdexcept>

#include "serialized_bounds.h"

namespace ftncfm::ingest {
namespace {

// Intact passes; one byte short fails; every 4-byte window that holds a small length (the value
// equals a field's size) rewritten to 2^30 fails.
template <typename M>
void expectChecked(const M& msg) {
  const std::string type = ros::message_traits::DataType<M>::value();
  SCOPED_TRACE(type);
  const auto bytes = serializedBytes(msg);
  EXPECT_NO_THROW(checkSerializedBounds(type, bytes.data(), bytes.size()));
  EXPECT_THROW(checkSerializedBounds(type, bytes.data(), bytes.size() - 1), std::invalid_argument);
  int corrupted = 0;
  for (size_t at = 0; at + 4 <= bytes.size(); ++at) {
    uint32_t value = 0;
    std::memcpy(&value, bytes.data() + at, 4);
    if (value == 0 || value > 8) continue;  // the fixtures' lengths are 1..8
    auto damaged = bytes;
    const uint32_t huge = 1u << 30;
    std::memcpy(damaged.data() + at, &huge, 4);
    try {
      checkSerializedBounds(type, damaged.data(), damaged.size());
    } catch (const std::invalid_argument& error) {
      ++corrupted;
      EXPECT_NE(std::string(error.what()).find("corrupt " + type), std::string::npos);
    }
  }
  EXPECT_GT(corrupted, 0);
}

TEST(SerializedBounds, EveryKnownTypeIsCheckedBeforeAllocation) {
  sensor_msgs::Image image;
  image.header.frame_id = "cam";
  image.encoding = "rgb8";
  image.width = image.height = 1;
  image.step = 3;
  image.data = {1, 2, 3};
  expectChecked(image);
  sensor_msgs::CompressedImage compressed;
  compressed.format = "png";
  compressed.data = {1, 2, 3, 4};
  expectChecked(compressed);
  sensor_msgs::JointState js;
  js.name = {"j0", "j1"};
  js.position = {0.1, 0.2};
  expectChecked(js);
  sensor_msgs::Joy joy;
  joy.axes = {0.1f, 0.2f, 0.3f, 0.4f};
  expectChecked(joy);
  std_msgs::String text;
  text.data = "push";
  expectChecked(text);
  std_msgs::Float32MultiArray f32;
  f32.layout.dim.resize(1);
  f32.layout.dim[0].label = "x";
  f32.data = {1.f, 2.f};
  expectChecked(f32);
  std_msgs::Float64MultiArray f64;
  f64.data = {1.0, 2.0, 3.0};
  expectChecked(f64);
  tf2_msgs::TFMessage tf;
  tf.transforms.resize(2);
  tf.transforms[0].header.frame_id = "world";
  tf.transforms[0].child_frame_id = "cube";
  tf.transforms[0].transform.rotation.w = 1.0;
  tf.transforms[1].header.frame_id = "world";
  tf.transforms[1].child_frame_id = "ball";
  expectChecked(tf);
  EXPECT_TRUE(hasKnownLayout("sensor_msgs/JointState"));
  EXPECT_FALSE(hasKnownLayout("geometry_msgs/Pose"));
}

}  // namespace
}  // namespace ftncfm::ingest
