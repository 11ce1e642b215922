#include <gtest/gtest.h>

#include <set>

#include "ftncfm_core/toy_dataset.h"
#include "ftncfm_models/model_config.h"
#include "ftncfm_models/normalizer.h"
#include "ftncfm_models/vocabulary.h"

namespace ftncfm::models {
namespace {

TEST(Vocabulary, SplitsOnNonLettersAndLowercases) {
  EXPECT_EQ(Vocabulary::words("Push the RED-cube2x, left!"),
            (std::vector<std::string>{"push", "the", "red", "cube", "x", "left"}));
  EXPECT_TRUE(Vocabulary::words(" 12 .. ").empty());
}

TEST(Vocabulary, BuildsIdsInFirstSeenOrderWithReservedTokens) {
  const auto v = Vocabulary::build({"Push the red block.", "push the BLUE block"});
  EXPECT_EQ(v.wordList(),
            (std::vector<std::string>{"<pad>", "<unk>", "push", "the", "red", "block", "blue"}));
  EXPECT_EQ(v.id("red"), 4);
  EXPECT_EQ(v.id("green"), Vocabulary::kUnk);
}

TEST(Vocabulary, EncodesUnknownWordsPadsAndTruncates) {
  const auto v = Vocabulary::build({"push the red block"});
  EXPECT_EQ(v.encode("Push the GREEN block", 6),
            (std::vector<int64_t>{2, 3, Vocabulary::kUnk, 5, Vocabulary::kPad, Vocabulary::kPad}));
  EXPECT_EQ(v.encode("push the red block", 2), (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(v.encode("red zebra"), (std::vector<int64_t>{4, Vocabulary::kUnk}));
}

TEST(Vocabulary, RoundTripsThroughWordListAndRejectsBadLists) {
  const auto v = Vocabulary::build({"push the red block"});
  EXPECT_EQ(Vocabulary::fromWords(v.wordList()).encode("the block red"), v.encode("the block red"));
  EXPECT_THROW(Vocabulary::fromWords({"red", "block"}), std::invalid_argument);
  EXPECT_THROW(Vocabulary::fromWords({"<pad>", "<unk>", "red", "red"}), std::invalid_argument);
}

TEST(Normalizer, StandardizesAndInverts) {
  const std::vector<float> a{1.f, 5.f}, b{3.f, 5.f};
  const auto n = Normalizer::fit({&a, &b});
  EXPECT_FLOAT_EQ(n.mean[0], 2.f);
  EXPECT_FLOAT_EQ(n.std[0], 1.f);
  EXPECT_FLOAT_EQ(n.std[1], 1e-3f);  // constant dimension: floored, stays finite
  EXPECT_EQ(n.normalize(a), (std::vector<float>{-1.f, 0.f}));
  const auto back = n.denormalize(n.normalize(b));
  EXPECT_FLOAT_EQ(back[0], 3.f);
  EXPECT_FLOAT_EQ(back[1], 5.f);
  EXPECT_THROW(n.normalize({1.f}), std::invalid_argument);
  const std::vector<float> ragged{1.f};
  EXPECT_THROW(Normalizer::fit({&a, &ragged}), std::invalid_argument);
  EXPECT_THROW(Normalizer::fit({}), std::invalid_argument);
}

TEST(ModelConfig, NamesTheBadField) {
  ModelConfig config;
  config.action_dim = 2;
  config.vocabulary_size = 4;
  EXPECT_NO_THROW(config.validate());
  config.heads = 3;  // 64 is not divisible by 3
  try {
    config.validate();
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("heads"), std::string::npos);
  }
  config.heads = 4;
  config.image_encoder = "vit";
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config.image_encoder = "film_keypoints";
  EXPECT_NO_THROW(config.validate());
  config.cnn_strides = {2, 2};  // one stride per conv
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config.cnn_strides.assign(config.cnn_channels.size(), 3);
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

TEST(ToyDataset, HasTheRequestedShapeAndSplit) {
  ToyDatasetOptions options;
  options.episodes = 5;
  options.steps_per_episode = 3;
  options.validation_episodes = 2;
  const auto data = makeToyDataset(options);
  ASSERT_EQ(data.samples.size(), 15u);
  EXPECT_EQ(data.train_indices.size(), 9u);
  EXPECT_EQ(data.validation_indices.size(), 6u);
  std::set<std::string> colors;
  for (const auto& s : data.samples) {
    EXPECT_EQ(s.obs.image.rgb.size(), 32u * 32u * 3u);
    EXPECT_EQ(s.obs.state.size(), 2u);
    EXPECT_EQ(s.action.size(), 2u);
    colors.insert(Vocabulary::words(s.obs.instruction)[2]);
  }
  EXPECT_GE(colors.size(), 2u);
}

}  // namespace
}  // namespace ftncfm::models
