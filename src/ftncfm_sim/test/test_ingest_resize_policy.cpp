// Closed-loop images reach the policy area-averaged to its input size, as ingest made them.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "ftncfm_sim/ingest_resize_policy.h"
#include "ftncfm_core/image_resize.h"

using namespace ftncfm;
using namespace ftncfm::sim;

namespace {

class RecordingPolicy : public Policy {
 public:
  std::vector<Observation> seen;
  std::vector<float> act(const Observation& obs) override {
    seen.push_back(obs);
    return {0.0f};
  }
  std::string name() const override { return "recording"; }
};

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

TEST(IngestResize, HalvingAveragesTwoByTwoBlocks) {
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

TEST(IngestResize, WrappedPolicySeesResizedImageAndSameRest) {
  auto inner = std::make_unique<RecordingPolicy>();
  RecordingPolicy* recorder = inner.get();
  IngestResizePolicy policy(std::move(inner), 2, 2);
  Observation obs;
  obs.image = gradient(4, 4);
  obs.instruction = "touch the red cube";
  obs.state = {0.1f};
  policy.act(obs);
  ASSERT_EQ(recorder->seen.size(), 1u);
  EXPECT_EQ(recorder->seen[0].image.rgb, resizeImage(obs.image, 2, 2).rgb);
  EXPECT_EQ(recorder->seen[0].instruction, obs.instruction);
  EXPECT_EQ(recorder->seen[0].state, obs.state);
}
