#include <gtest/gtest.h>

#include "ftncfm_ros/conversions.h"

namespace ftncfm_ros {
namespace {

ftncfm::Image gradient(int w, int h) {
  ftncfm::Image image;
  image.width = w;
  image.height = h;
  image.rgb.resize(static_cast<size_t>(w) * h * 3);
  for (size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = static_cast<uint8_t>(i * 7);
  return image;
}

TEST(Conversions, ImageRoundTripsAsRgb8) {
  const ftncfm::Image image = gradient(5, 3);
  const sensor_msgs::Image msg = toRos(image, ros::Time(2.5), "camera");
  EXPECT_EQ(msg.encoding, "rgb8");
  EXPECT_EQ(msg.step, 15u);
  EXPECT_EQ(msg.header.frame_id, "camera");
  EXPECT_EQ(fromRos(msg).rgb, image.rgb);
}

TEST(Conversions, Bgr8AndMono8BecomeRgb) {
  sensor_msgs::Image msg;
  msg.width = 1;
  msg.height = 1;
  msg.step = 3;
  msg.encoding = "bgr8";
  msg.data = {10, 20, 30};
  EXPECT_EQ(fromRos(msg).rgb, (std::vector<uint8_t>{30, 20, 10}));
  msg.encoding = "mono8";
  msg.step = 1;
  msg.data = {99};
  EXPECT_EQ(fromRos(msg).rgb, (std::vector<uint8_t>{99, 99, 99}));
}

TEST(Conversions, RejectsUnknownEncodingAndWrongSize) {
  sensor_msgs::Image msg;
  msg.width = 2;
  msg.height = 2;
  msg.step = 6;
  msg.encoding = "rgb16";
  msg.data.resize(12);
  EXPECT_THROW(fromRos(msg), std::invalid_argument);
  msg.encoding = "rgb8";
  msg.data.resize(11);
  EXPECT_THROW(fromRos(msg), std::invalid_argument);
}

TEST(Conversions, SampleIdAndProgress) {
  const ftncfm::SampleId id{"a.bag", 3, 9};
  EXPECT_EQ(fromRos(toRos(id)), id);
  ftncfm::Progress p;
  p.stage = "scoring";
  p.done = 4;
  p.total = 8;
  p.eta_seconds = 1.5;
  const auto msg = toRos(p);
  EXPECT_EQ(msg.stage, "scoring");
  EXPECT_EQ(msg.done, 4u);
  EXPECT_EQ(msg.total, 8u);
  EXPECT_FLOAT_EQ(msg.eta_seconds, 1.5f);
  EXPECT_TRUE(std::isnan(msg.loss));
}

}  // namespace
}  // namespace ftncfm_ros
