// Generic decoding (message_definition.h, numeric_field_reader.h): messages serialized by roscpp
// read back by path from their definition text alone, equal to the fields roscpp wrote; a type
// not installed here (a controller state); bad definitions, bad paths and corrupt bytes refused
// with what and where.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/serialization.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>

#include <cstring>
#include <stdexcept>

#include "ftncfm_ingest/numeric_field_reader.h"
#include "serialized_bounds.h"
#include "ftncfm_ingest/synthetic_bag.h"

namespace ftncfm::ingest {
namespace {

template <typename M>
NumericFieldReader readerOf(const std::vector<std::string>& paths) {
  return NumericFieldReader(MessageDefinition(ros::message_traits::DataType<M>::value(),
                                              ros::message_traits::Definition<M>::value()),
                            paths);
}

std::vector<std::string> names(const PickedValues& v) {
  std::vector<std::string> out;
  for (const auto& x : v.values) out.push_back(x.name);
  return out;
}
std::vector<double> values(const PickedValues& v) {
  std::vector<double> out;
  for (const auto& x : v.values) out.push_back(x.value);
  return out;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(NumericFieldReader, PoseStampedByPathsInTheGivenOrderWithTheHeaderStamp) {
  geometry_msgs::PoseStamped pose;
  pose.header.stamp = ros::Time(12, 500);
  pose.header.frame_id = "base_link";
  pose.pose.position.x = 0.25;
  pose.pose.position.y = -1.5;
  pose.pose.position.z = 2.0;
  pose.pose.orientation.w = 0.5;
  pose.pose.orientation.z = -0.5;
  const auto reader = readerOf<geometry_msgs::PoseStamped>({"pose.orientation", "pose.position.x"});
  const auto bytes = serializedBytes(pose);
  const PickedValues v = reader.read(bytes.data(), bytes.size());
  EXPECT_EQ(names(v), (std::vector<std::string>{"pose.orientation.x", "pose.orientation.y",
                                                "pose.orientation.z", "pose.orientation.w",
                                                "pose.position.x"}));
  EXPECT_EQ(values(v), (std::vector<double>{0.0, 0.0, -0.5, 0.5, 0.25}));
  ASSERT_TRUE(v.stamp_ns.has_value());
  EXPECT_EQ(*v.stamp_ns, 12000000500);
}

TEST(NumericFieldReader, TwistStampedOdometryJointStateAndJoy) {
  geometry_msgs::TwistStamped twist;
  twist.twist.linear.x = 0.1;
  twist.twist.linear.y = 0.2;
  twist.twist.linear.z = 0.3;
  twist.twist.angular.z = 0.4;
  auto bytes = serializedBytes(twist);
  const auto t = readerOf<geometry_msgs::TwistStamped>({"twist.linear", "twist.angular.z"})
                     .read(bytes.data(), bytes.size());
  EXPECT_EQ(values(t), (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_FALSE(t.stamp_ns.has_value());  // an unset stamp: the caller uses the receive time

  nav_msgs::Odometry odom;
  odom.header.frame_id = "odom";
  odom.child_frame_id = "base";
  odom.pose.pose.position.x = 3.0;
  odom.pose.covariance[35] = 9.0;
  odom.twist.twist.angular.z = -0.7;
  bytes = serializedBytes(odom);
  const auto o =
      readerOf<nav_msgs::Odometry>({"pose.pose.position.x", "twist.twist.angular.z",
                                    "pose.covariance[35]"})
          .read(bytes.data(), bytes.size());
  EXPECT_EQ(names(o), (std::vector<std::string>{"pose.pose.position.x", "twist.twist.angular.z",
                                                "pose.covariance[35]"}));
  EXPECT_EQ(values(o), (std::vector<double>{3.0, -0.7, 9.0}));

  sensor_msgs::JointState js;
  js.name = {"shoulder", "elbow"};
  js.position = {0.5, -0.25};
  js.velocity = {1.0, 2.0};
  bytes = serializedBytes(js);
  const auto j = readerOf<sensor_msgs::JointState>({"position"}).read(bytes.data(), bytes.size());
  EXPECT_EQ(names(j), (std::vector<std::string>{"position[0]", "position[1]"}));
  EXPECT_EQ(values(j), (std::vector<double>{0.5, -0.25}));

  sensor_msgs::Joy joy;
  joy.axes = {0.5f, -1.0f, 0.25f};
  joy.buttons = {1, 0};
  bytes = serializedBytes(joy);
  EXPECT_EQ(values(readerOf<sensor_msgs::Joy>({"axes"}).read(bytes.data(), bytes.size())),
            (std::vector<double>{0.5, -1.0, 0.25}));
  EXPECT_EQ(values(readerOf<sensor_msgs::Joy>({"buttons[1]", "axes[2]"})
                       .read(bytes.data(), bytes.size())),
            (std::vector<double>{0.0, 0.25}));
  const std::string short_axes =
      errorOf([&] { readerOf<sensor_msgs::Joy>({"axes[3]"}).read(bytes.data(), bytes.size()); });
  EXPECT_NE(short_axes.find("axes has 3 entries, the path asks for [3]"), std::string::npos)
      << short_axes;
}

TEST(NumericFieldReader, AControllerStateTypeNotInstalledHere) {
  ControllerState state;
  state.joint_names = {"a", "b", "c"};
  state.actual = {0.1, 0.2, 0.3};
  state.desired = {1.1, 1.2, 1.3};
  state.stamp_s = 4.0;
  const auto bytes = serializeControllerState(state);
  const NumericFieldReader reader(
      MessageDefinition(kControllerStateType, controllerStateDefinition()),
      {"actual.positions"});
  const PickedValues v = reader.read(bytes.data(), bytes.size());
  EXPECT_EQ(names(v), (std::vector<std::string>{"actual.positions[0]", "actual.positions[1]",
                                                "actual.positions[2]"}));
  EXPECT_EQ(values(v), state.actual);
  EXPECT_EQ(v.stamp_ns, int64_t{4000000000});
  // The whole point: time_from_start (a duration) in seconds after the arrays.
  const auto desired = NumericFieldReader(reader.definition(), {"desired"})
                           .read(bytes.data(), bytes.size());
  EXPECT_EQ(values(desired), (std::vector<double>{1.1, 1.2, 1.3, 0.0}));
}

TEST(MessageDefinition, ParsesConstantsFixedArraysAndRelativeNames) {
  const std::string text =
      "# a comment\n"
      "uint8 MODE_A=1  # a constant is not serialized\n"
      "string NAME=x=y\n"
      "Header header\n"
      "Point[2] corners\n"
      "int16[3] counts\n"
      "time when\n"
      "================================================================================\n"
      "MSG: std_msgs/Header\n"
      "uint32 seq\ntime stamp\nstring frame_id\n"
      "================================================================================\n"
      "MSG: my_pkg/Point\n"
      "float32 x\nfloat32 y\n";
  const MessageDefinition d("my_pkg/Thing", text);
  ASSERT_EQ(d.root().fields.size(), 4u);
  EXPECT_EQ(d.type(d.root().fields[1].message).name, "my_pkg/Point");
  EXPECT_EQ(d.root().fields[1].fixed_length, 2u);
  EXPECT_FALSE(d.root().fixed);
  EXPECT_EQ(d.root().min_size, 4u + 8 + 4 + 16 + 6 + 8);
  std::vector<uint8_t> bytes(d.root().min_size, 0);
  const float x = 1.5f;
  std::memcpy(bytes.data() + 16 + 8, &x, 4);  // corners[1].x
  const int16_t c = -3;
  std::memcpy(bytes.data() + 16 + 16 + 4, &c, 2);  // counts[2]
  const auto v = NumericFieldReader(d, {"corners[1].x", "counts[2]", "when"})
                     .read(bytes.data(), bytes.size());
  EXPECT_EQ(values(v), (std::vector<double>{1.5, -3.0, 0.0}));
}

TEST(MessageDefinition, BadDefinitionsAndPathsAreNamed) {
  EXPECT_EQ(errorOf([] { MessageDefinition("a/B", "c/D inner\n"); }),
            "message definition of a/B, line 1: nested type c/D has no 'MSG: c/D' section");
  EXPECT_EQ(errorOf([] { MessageDefinition("a/B", "float64 x y\n"); }),
            "message definition of a/B, line 1: expected 'type name', got 'float64 x y'");
  EXPECT_EQ(errorOf([] { MessageDefinition("a/B", "C c\n====\nMSG: a/C\nB b\n"); }),
            "message definition of a/B, line 4: type a/B contains itself");
  EXPECT_EQ(errorOf([] { MessageDefinition("a/B", "float64[x] v\n"); }),
            "message definition of a/B, line 1: bad array length in 'float64[x]'");
  const MessageDefinition d(ros::message_traits::DataType<sensor_msgs::JointState>::value(),
                            ros::message_traits::Definition<sensor_msgs::JointState>::value());
  EXPECT_EQ(errorOf([&] { NumericFieldReader(d, {"positions"}); }),
            "field path 'positions' in sensor_msgs/JointState: sensor_msgs/JointState has no "
            "field 'positions' (it has: header, name, position, velocity, effort)");
  EXPECT_EQ(errorOf([&] { NumericFieldReader(d, {"name"}); }),
            "field path 'name' in sensor_msgs/JointState: 'name' is a string, not a number");
  EXPECT_EQ(errorOf([&] { NumericFieldReader(d, {"position.x"}); }),
            "field path 'position.x' in sensor_msgs/JointState: 'position' is not a message");
}

TEST(NumericFieldReader, CorruptBytesAreRefusedBeforeAnyAllocation) {
  sensor_msgs::JointState js;
  js.name = {"j0"};
  js.position = {0.5};
  auto bytes = serializedBytes(js);
  const auto reader = readerOf<sensor_msgs::JointState>({"position"});
  const size_t position_count_at = 4 + 8 + 4 + 4 + 4 + 2;  // header, name[1] = "j0"
  const uint32_t huge = 1u << 31;
  std::memcpy(bytes.data() + position_count_at, &huge, 4);
  EXPECT_EQ(errorOf([&] { reader.read(bytes.data(), bytes.size()); }),
            "corrupt sensor_msgs/JointState message (46 bytes): position of 2147483648 entries "
            "needs at least 2147483648 x 8 bytes, only 16 remain");
  bytes = serializedBytes(js);
  bytes.push_back(0);
  EXPECT_EQ(errorOf([&] { reader.read(bytes.data(), bytes.size()); }),
            "corrupt sensor_msgs/JointState message (47 bytes): 1 bytes left after the last field");
  bytes.resize(10);
  EXPECT_NE(errorOf([&] { reader.read(bytes.data(), bytes.size()); }).find("corrupt"),
            std::string::npos);
}

}  // namespace
}  // namespace ftncfm::ingest
