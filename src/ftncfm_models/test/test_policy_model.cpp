#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>

#include "ftncfm_core/image_resize.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/policy_net.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_models/torch_policy.h"

namespace ftncfm::models {
namespace {

std::vector<size_t> allOf(const Dataset& data) {
  std::vector<size_t> indices(data.samples.size());
  std::iota(indices.begin(), indices.end(), size_t{0});
  return indices;
}

std::vector<Observation> observationsOf(const Dataset& data) {
  std::vector<Observation> observations;
  for (const auto& s : data.samples) observations.push_back(s.obs);
  return observations;
}

class PolicyModelTest : public ::testing::Test {
 protected:
  void SetUp() override { setTorchThreads(1); }
  std::string path(const std::string& name) const { return directory_.file(name); }

  std::string readBytes(const std::string& file) const {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  void writeBytes(const std::string& file, const std::string& bytes) const {
    std::ofstream(file, std::ios::binary) << bytes;
  }
  // The message load() throws for a file with these bytes.
  std::string loadError(const std::string& bytes) const {
    const auto file = path("broken.ckpt");
    writeBytes(file, bytes);
    try {
      PolicyModel::load(file);
    } catch (const std::runtime_error& error) {
      return error.what();
    }
    return "";
  }

  test::TempDir directory_{"policy_model", test::TempDir::kPerTest};
  Dataset data_ = test::tinyDataset(3, 4, 1);
};

TEST_F(PolicyModelTest, HasTheConfiguredShapeAndFiniteOutputs) {
  const auto model = PolicyModel::forData(test::tinyModelConfig(), data_, data_.train_indices, 7);
  EXPECT_EQ(model.config().state_dim, 2);
  EXPECT_EQ(model.config().action_dim, 2);
  EXPECT_EQ(model.metadata().action_names, data_.action_names);
  const auto actions = model.predict(observationsOf(data_));
  ASSERT_EQ(actions.size(), data_.samples.size());
  for (const auto& a : actions) {
    ASSERT_EQ(a.size(), 2u);
    EXPECT_TRUE(std::isfinite(a[0]) && std::isfinite(a[1]));
  }
  const auto h = model.features(data_, {0, 1});
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].size(), 32u + 2u);  // [e ; normalized action]
  EXPECT_EQ(model.flatParameters().size(), model.parameterCount());
}

TEST_F(PolicyModelTest, DefaultModelSizeIsInTheIntendedRange) {
  auto data = test::tinyDataset(2, 2, 1);
  ModelConfig config;  // the default 64x64 model; toy images are resized
  const auto model = PolicyModel::forData(config, data, data.train_indices, 1);
  EXPECT_GE(model.parameterCount(), 100000u);
  EXPECT_LE(model.parameterCount(), 500000u);
  EXPECT_EQ(model.predict({data.samples[0].obs})[0].size(), 2u);
}

TEST_F(PolicyModelTest, SameSeedSameWeightsOtherSeedOtherWeights) {
  const auto a = PolicyModel::forData(test::tinyModelConfig(), data_, data_.train_indices, 3);
  const auto b = PolicyModel::forData(test::tinyModelConfig(), data_, data_.train_indices, 3);
  const auto c = PolicyModel::forData(test::tinyModelConfig(), data_, data_.train_indices, 4);
  EXPECT_EQ(a.flatParameters(), b.flatParameters());
  EXPECT_NE(a.flatParameters(), c.flatParameters());
}

TEST_F(PolicyModelTest, OutputAndEmbeddingIgnoreTheAction) {
  const auto model = PolicyModel::forData(test::tinyModelConfig(), data_, data_.train_indices, 5);
  Dataset changed = data_;
  for (auto& s : changed.samples) s.action = {s.action[0] + 0.7f, s.action[1] - 1.3f};
  const auto indices = allOf(data_);
  EXPECT_EQ(model.predict(observationsOf(data_)), model.predict(observationsOf(changed)));
  EXPECT_EQ(model.embeddings(data_, indices), model.embeddings(changed, indices));
  const auto h = model.features(data_, indices), h_changed = model.features(changed, indices);
  const size_t e_size = static_cast<size_t>(model.config().d_model);
  for (size_t i = 0; i < indices.size(); ++i) {
    const std::vector<float> e(h[i].begin(), h[i].begin() + e_size);
    const std::vector<float> e_changed(h_changed[i].begin(), h_changed[i].begin() + e_size);
    EXPECT_EQ(e, e_changed);
    // The action part is the normalized action: it moves by the change over the action std.
    EXPECT_NEAR(h_changed[i][e_size] - h[i][e_size], 0.7f / model.actionNormalizer().std[0], 1e-4);
    EXPECT_NEAR(h_changed[i][e_size + 1] - h[i][e_size + 1],
                -1.3f / model.actionNormalizer().std[1], 1e-4);
  }
  // The observation does matter: another image changes the output.
  Dataset other_image = data_;
  other_image.samples[0].obs.image = data_.samples[5].obs.image;
  EXPECT_NE(model.predict({data_.samples[0].obs}), model.predict({other_image.samples[0].obs}));
}

TEST_F(PolicyModelTest, CheckpointRoundTripGivesIdenticalOutputs) {
  const auto model = PolicyModel::forData(test::tinyModelConfig(), data_, data_.train_indices, 9);
  model.save(path("policy.ckpt"));
  const auto loaded = PolicyModel::load(path("policy.ckpt"));
  EXPECT_EQ(loaded.flatParameters(), model.flatParameters());
  EXPECT_EQ(loaded.predict(observationsOf(data_)), model.predict(observationsOf(data_)));
  EXPECT_EQ(loaded.features(data_, allOf(data_)), model.features(data_, allOf(data_)));
  EXPECT_EQ(loaded.vocabulary().wordList(), model.vocabulary().wordList());
  EXPECT_EQ(loaded.stateNormalizer().mean, model.stateNormalizer().mean);
  EXPECT_EQ(loaded.actionNormalizer().std, model.actionNormalizer().std);
  EXPECT_EQ(loaded.metadata().state_names, data_.state_names);
  EXPECT_EQ(loaded.metadata().control_rate_hz, data_.control_rate_hz);
  EXPECT_EQ(loaded.config().image_width, 16);
  // A clone is a deep copy.
  EXPECT_EQ(model.clone().flatParameters(), model.flatParameters());
}

TEST_F(PolicyModelTest, EveryImageEncoderWorksAndRoundTrips) {
  for (const std::string encoder : {"cnn_patches", "cnn_keypoints", "film_keypoints"}) {
    SCOPED_TRACE(encoder);
    auto config = test::tinyModelConfig();
    config.image_encoder = encoder;
    config.keypoints = 4;
    config.cnn_strides = {2, 1};  // an 8x8 map: keypoints need room to move
    const auto model = PolicyModel::forData(config, data_, data_.train_indices, 2);
    model.save(path(encoder + ".ckpt"));
    const auto loaded = PolicyModel::load(path(encoder + ".ckpt"));
    EXPECT_EQ(loaded.config().image_encoder, encoder);
    EXPECT_EQ(loaded.config().cnn_strides, config.cnn_strides);
    const auto predictions = model.predict(observationsOf(data_));
    EXPECT_EQ(loaded.predict(observationsOf(data_)), predictions);
    for (const auto& action : predictions) {
      for (float a : action) EXPECT_TRUE(std::isfinite(a));
    }
  }
}

// The ordered FiLM condition tells word order apart, the mean one cannot; the option adds its
// Linear without changing how any other parameter is drawn; it survives a checkpoint.
TEST_F(PolicyModelTest, OrderedFilmConditionSeesWordOrder) {
  auto config = test::tinyModelConfig();
  config.image_encoder = "film_keypoints";
  config.keypoints = 4;
  config.cnn_strides = {2, 1};
  auto mean = PolicyModel::forData(config, data_, data_.train_indices, 2);
  config.film_condition = "ordered";
  auto ordered = PolicyModel::forData(config, data_, data_.train_indices, 2);

  // Two instructions with the same words in another order (ids 2..4, one padded slot).
  const auto tokens = torch::tensor({2, 3, 4, 0, 4, 3, 2, 0}, torch::kLong).view({2, 4});
  const auto padding = tokens.eq(0);
  for (PolicyModel* model : {&mean, &ordered}) {
    PolicyNetImpl& net = model->net();
    torch::NoGradGuard no_grad;
    const auto words = net.named_modules()["word_embedding"]->as<torch::nn::Embedding>()->forward(
        tokens);
    const auto c = net.instructionCondition(words, padding);
    ASSERT_EQ(c.sizes(), (std::vector<int64_t>{2, config.d_model}));
    const bool same = torch::allclose(c[0], c[1], 1e-6, 1e-6);
    EXPECT_EQ(same, model == &mean) << model->config().film_condition;
  }
  // Every parameter of the mean model exists, equal, in the ordered one (drawn before the new one).
  const auto a = mean.net().named_parameters(), b = ordered.net().named_parameters();
  EXPECT_EQ(b.size(), a.size() + 2);  // ordered_condition.weight and .bias
  for (const auto& item : a) {
    ASSERT_TRUE(b.contains(item.key())) << item.key();
    EXPECT_TRUE(torch::equal(item.value(), b[item.key()])) << item.key();
  }
  ordered.save(path("ordered.ckpt"));
  const auto loaded = PolicyModel::load(path("ordered.ckpt"));
  EXPECT_EQ(loaded.config().film_condition, "ordered");
  EXPECT_EQ(loaded.predict(observationsOf(data_)), ordered.predict(observationsOf(data_)));
  config.film_condition = "sideways";
  EXPECT_THROW(PolicyModel::forData(config, data_, data_.train_indices, 2), std::invalid_argument);
}

TEST_F(PolicyModelTest, BrokenCheckpointsGiveClearErrors) {
  const auto model = PolicyModel::forData(test::tinyModelConfig(), data_, data_.train_indices, 9);
  model.save(path("policy.ckpt"));
  const std::string good = readBytes(path("policy.ckpt"));

  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x40);
  EXPECT_NE(loadError(flipped).find("corrupt"), std::string::npos) << loadError(flipped);
  EXPECT_NE(loadError(good.substr(0, good.size() - 100)).find("corrupt or truncated"),
            std::string::npos);
  EXPECT_NE(loadError("PK\x03\x04 a zip file").find("not an ftncfm checkpoint"), std::string::npos);
  std::string newer = good;
  newer[8] = 7;  // the format version field
  EXPECT_NE(loadError(newer).find("format version 7"), std::string::npos) << loadError(newer);
  try {
    PolicyModel::load(path("missing.ckpt"));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing.ckpt"), std::string::npos);
  }
  EXPECT_EQ(loadError(good), "");
}

TEST_F(PolicyModelTest, TorchPolicyActsLikeTheModelAndResizesImages) {
  const auto model = PolicyModel::forData(test::tinyModelConfig(), data_, data_.train_indices, 11);
  model.save(path("policy.ckpt"));
  TorchPolicy policy(path("policy.ckpt"), 1);
  EXPECT_NE(policy.name().find("policy.ckpt"), std::string::npos);
  const Observation& obs = data_.samples[2].obs;
  EXPECT_EQ(policy.act(obs), model.act(obs));
  EXPECT_EQ(policy.act(obs), model.predict({obs})[0]);

  // A 32x32 camera image is resized to the model's 16x16 input.
  Observation big = obs;
  big.image.width = big.image.height = 32;
  big.image.rgb.assign(32 * 32 * 3, 0);
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 32; ++x) {
      std::copy_n(obs.image.pixel(x / 2, y / 2), 3, big.image.pixel(x, y));
    }
  }
  const auto action = policy.act(big);
  ASSERT_EQ(action.size(), 2u);
  // The model resizes with the area resize ingest uses: averaging a 2x nearest upsample gives the
  // original pixels back, so the action is the same to the bit.
  EXPECT_EQ(action, policy.act(obs));

  Observation bad_state = obs;
  bad_state.state.push_back(0.f);
  EXPECT_THROW(policy.act(bad_state), std::invalid_argument);
}

// The model owns its input transform: a frame of any size gives exactly the action of that frame
// passed through resizeImage (the function ingest made the training images with).
TEST_F(PolicyModelTest, ModelInputTransformIsTheIngestResize) {
  const auto model = PolicyModel::forData(test::tinyModelConfig(), data_, data_.train_indices, 5);
  Observation frame = data_.samples[1].obs;
  frame.image.width = 40;
  frame.image.height = 24;
  frame.image.rgb.resize(40 * 24 * 3);
  for (size_t i = 0; i < frame.image.rgb.size(); ++i) {
    frame.image.rgb[i] = static_cast<uint8_t>((i * 37 + i / 7) % 251);
  }
  Observation ingested = frame;
  ingested.image = resizeImage(frame.image, 16, 16);
  EXPECT_EQ(model.act(frame), model.act(ingested));
  EXPECT_EQ(model.predict({frame, ingested})[0], model.predict({frame, ingested})[1]);
}

}  // namespace
}  // namespace ftncfm::models
