// The one image resize (ingest, evaluation and the model's own input transform all use it).
#include <gtest/gtest.h>

#include <stdexcept>

#include "ftncfm_core/image_resize.h"

using namespace ftncfm;

namespace {

Image gradient(int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) image.rgb.push_back(static_cast<uint8_t>(10 * x + 40 * y + c));
  return image;
}

}  // namespace

TEST(ImageResize, HalvingAveragesTwoByTwoBlocks) {
  const Image image = gradient(4, 4);
  const Image half = resizeImage(image, 2, 2);
  ASSERT_EQ(half.width, 2);
  ASSERT_EQ(half.height, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x)
      for (int c = 0; c < 3; ++c) {
        const int sum = image.pixel(2 * x, 2 * y)[c] + image.pixel(2 * x + 1, 2 * y)[c] +
                        image.pixel(2 * x, 2 * y + 1)[c] + image.pixel(2 * x + 1, 2 * y + 1)[c];
        EXPECT_NEAR(half.pixel(x, y)[c], sum / 4.0, 0.5) << x << "," << y << "," << c;
      }
  EXPECT_EQ(resizeImage(image, 4, 4).rgb, image.rgb);
  EXPECT_THROW(resizeImage(image, 0, 2), std::invalid_argument);
}
