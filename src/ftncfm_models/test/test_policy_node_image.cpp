// policy_node's camera input: sensor_msgs/Image (rgb8 / bgr8, padded rows) as the model's rgb Image.
#include <gtest/gtest.h>

#include "ftncfm_models/policy_node.h"

namespace {

// 2x2 pixels, each (10*i+1, 10*i+2, 10*i+3), rows padded by two bytes.
sensor_msgs::Image paddedImage(const std::string& encoding) {
  sensor_msgs::Image msg;
  msg.width = msg.height = 2;
  msg.encoding = encoding;
  msg.step = 8;
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 2; ++x) {
      const uint8_t base = static_cast<uint8_t>(10 * (2 * y + x));
      const uint8_t c[3] = {static_cast<uint8_t>(base + 1), static_cast<uint8_t>(base + 2),
                            static_cast<uint8_t>(base + 3)};
      if (encoding == "bgr8") {
        msg.data.insert(msg.data.end(), {c[2], c[1], c[0]});
      } else {
        msg.data.insert(msg.data.end(), {c[0], c[1], c[2]});
      }
    }
    msg.data.insert(msg.data.end(), {0xEE, 0xEE});
  }
  return msg;
}

const std::vector<uint8_t> kRgb{1, 2, 3, 11, 12, 13, 21, 22, 23, 31, 32, 33};

TEST(PolicyNodeImage, Rgb8AndBgr8GiveTheSameRgbPixelsWithoutRowPadding) {
  for (const std::string encoding : {"rgb8", "bgr8"}) {
    const ftncfm::Image image = ftncfm::models::imageFromRos(paddedImage(encoding));
    EXPECT_EQ(image.width, 2);
    EXPECT_EQ(image.height, 2);
    EXPECT_EQ(image.rgb, kRgb) << encoding;
  }
}

TEST(PolicyNodeImage, RejectsOtherEncodingsAndShortData) {
  try {
    ftncfm::models::imageFromRos(paddedImage("mono8"));
    FAIL() << "mono8 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mono8"), std::string::npos) << e.what();
  }
  sensor_msgs::Image short_data = paddedImage("rgb8");
  short_data.data.resize(10);
  EXPECT_THROW(ftncfm::models::imageFromRos(short_data), std::invalid_argument);
  sensor_msgs::Image narrow_step = paddedImage("rgb8");
  narrow_step.step = 5;
  EXPECT_THROW(ftncfm::models::imageFromRos(narrow_step), std::invalid_argument);
}

}  // namespace
