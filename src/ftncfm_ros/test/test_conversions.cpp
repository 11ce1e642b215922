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

TEST(Conversions, ImageBecomesRgb8WithItsBytes) {
  const ftncfm::Image image = gradient(5, 3);
  const sensor_msgs::Image msg = toRos(image, ros::Time(2.5), "camera");
  EXPECT_EQ(msg.encoding, "rgb8");
  EXPECT_EQ(msg.step, 15u);
  EXPECT_EQ(msg.header.frame_id, "camera");
  EXPECT_EQ(msg.width, 5u);
  EXPECT_EQ(msg.height, 3u);
  EXPECT_EQ(msg.header.stamp, ros::Time(2.5));
  EXPECT_EQ(msg.data, image.rgb);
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
