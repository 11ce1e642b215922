// The guide-encoder feature network: its h equals the feature job's h on real samples, gradients
// reach the synthetic inputs and never the network, and the distiller runs on it.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <map>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_distill/distiller.h"
#include "ftncfm_distill/guide_features.h"
#include "ftncfm_distill/real_data.h"
#include "ftncfm_models/feature_job.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/test_support/tiny_model.h"

namespace ftncfm::distill {
namespace {

class GuideFeaturesTest : public ::testing::Test {
 protected:
  GuideFeaturesTest() : dir_("distill_guide", ftncfm::test::TempDir::kPerTest) {
    files_ = ftncfm::test::writeModelFixture(dir_.str());
    data_ = loadDatasetCache(files_.dataset_path);
    RealDataOptions options;
    options.image_width = options.image_height = 16;
    set_ = buildRealTasks(data_, options);
  }

  GuideFeatures network() {
    std::vector<std::string> instructions;
    for (const auto& task : set_.tasks) instructions.push_back(task.instruction);
    return GuideFeatures(models::PolicyModel::load(files_.model_path), instructions);
  }

  ftncfm::test::TempDir dir_;
  ftncfm::test::ModelFixtureFiles files_;
  Dataset data_;
  RealTaskSet set_;
};

TEST_F(GuideFeaturesTest, RealFeaturesEqualTheFeatureJob) {
  models::FeatureJobSpec spec;
  spec.dataset_path = files_.dataset_path;
  spec.model_path = files_.model_path;
  spec.chunk_size = 7;
  const models::FeatureSet job = models::computeFeatureSet(spec, {}, CancelToken());
  std::map<std::string, std::vector<float>> expected;
  for (const auto& chunk : job.chunks) {
    for (size_t i = 0; i < chunk.ids.size(); ++i) expected[chunk.ids[i].str()] = chunk.h[i];
  }
  GuideFeatures net = network();
  EXPECT_EQ(net.featureDim(), static_cast<int64_t>(job.dimension));
  computeRealFeatures(set_, net, 5);
  size_t compared = 0;
  for (const RealTaskData& task : set_.tasks) {
    ASSERT_TRUE(task.features.defined());
    ASSERT_EQ(task.features.sizes().vec(), (std::vector<int64_t>{task.size(), net.featureDim()}));
    for (int64_t row = 0; row < task.size(); ++row) {
      const auto& h = expected.at(task.ids[static_cast<size_t>(row)]);
      const at::Tensor mine = task.features[row];
      for (size_t d = 0; d < h.size(); ++d) {
        EXPECT_NEAR(mine[static_cast<int64_t>(d)].item<float>(), h[d], 1e-5)
            << task.ids[static_cast<size_t>(row)] << " entry " << d;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, data_.train_indices.size());
  EXPECT_LT(compared, data_.samples.size());  // validation samples are not on the real side

  // features(..., task) is the same network with the task's one instruction on every row.
  const RealTaskData& task = set_.tasks[0];
  const at::Tensor images = task.images.to(at::kFloat).div(255.0);
  const std::vector<std::string> same(static_cast<size_t>(task.size()), task.instruction);
  EXPECT_TRUE(at::allclose(net.features(images, task.states, task.actions, 0),
                           net.featuresWithInstructions(images, task.states, task.actions, 0, same),
                           1e-6, 1e-6));
}

TEST_F(GuideFeaturesTest, GradientsReachTheSyntheticInputsNotTheNetwork) {
  GuideFeatures net = network();
  const RealTaskData& task = set_.tasks[1];
  const at::Tensor images =
      task.images.narrow(0, 0, 4).to(at::kFloat).div(255.0).requires_grad_(true);
  const at::Tensor states = task.states.narrow(0, 0, 4).clone().requires_grad_(true);
  const at::Tensor actions = task.actions.narrow(0, 0, 4).clone().requires_grad_(true);
  const at::Tensor h = net.features(images, states, actions, 1);
  ASSERT_TRUE(h.requires_grad());
  h.pow(2).sum().backward();
  for (const at::Tensor& input : {images, states, actions}) {
    ASSERT_TRUE(input.grad().defined());
    EXPECT_TRUE(input.grad().isfinite().all().item<bool>());
    EXPECT_GT(input.grad().abs().sum().item<double>(), 0.0);
  }
  ASSERT_FALSE(net.parameters().empty());
  for (const at::Tensor& parameter : net.parameters()) {
    EXPECT_FALSE(parameter.requires_grad());
    EXPECT_FALSE(parameter.grad().defined());
  }
  EXPECT_THROW(net.features(images, states, actions, 2), std::invalid_argument);
  EXPECT_THROW(net.features(images.narrow(3, 0, 8), states, actions, 0), std::invalid_argument);
  EXPECT_THROW(net.features(images, states.narrow(1, 0, 1), actions, 0), std::invalid_argument);
  EXPECT_THROW(net.featuresWithInstructions(images, states, actions, 1, {"one"}),
               std::invalid_argument);
}

TEST_F(GuideFeaturesTest, DistillerRunsOnTheGuideAndLeavesItUnchanged) {
  GuideFeatures net = network();
  const std::vector<float> before = net.model().flatParameters();
  computeRealFeatures(set_, net);
  DistillParams params;
  params.ratio = 0.2;
  params.max_iterations = 3;
  params.plateau_window = 0;
  params.psi.frequencies = 64;
  params.synthetic_lr = 0.05;
  Distiller distiller(net, set_.tasks, params);
  std::vector<at::Tensor> initial;
  for (const auto& s : distiller.synthetic()) initial.push_back(s.images.clone());
  const DistillResult result = distiller.run();
  EXPECT_EQ(result.iterations, 3);
  ASSERT_EQ(result.tasks.size(), 2u);
  bool moved = false;
  for (size_t t = 0; t < result.tasks.size(); ++t) {
    const SyntheticTask& s = result.tasks[t].synthetic;
    EXPECT_EQ(s.instruction, set_.tasks[t].instruction);
    EXPECT_EQ(result.tasks[t].nearest_ids.size(), static_cast<size_t>(s.size()));
    EXPECT_GE(s.images.min().item<float>(), 0.0f);
    EXPECT_LE(s.images.max().item<float>(), 1.0f);
    moved = moved || !at::equal(s.images, initial[t]);
  }
  EXPECT_TRUE(moved) << "no gradient reached the synthetic images";
  EXPECT_EQ(net.model().flatParameters(), before);
}

}  // namespace
}  // namespace ftncfm::distill
