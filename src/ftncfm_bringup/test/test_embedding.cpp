// The rviz embedding without ROS communication: the PCA finds the data's axes (fitted once, then
// applied to any sample), the scene joins features with weights, and the messages carry the
// fields rviz and rqt_plot read.
#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>

#include "ftncfm_bringup/embedding_messages.h"
#include "ftncfm_bringup/embedding_pca.h"
#include "ftncfm_bringup/embedding_scene.h"

namespace ftncfm::bringup {
namespace {

// Rows = mean + a * u + b * v + tiny noise in 6-D, with var(a) >> var(b).
std::vector<std::vector<float>> planeData(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> a(0.0, 3.0), b(0.0, 1.0), noise(0.0, 1e-3);
  const double u[6] = {0.6, 0.0, 0.8, 0.0, 0.0, 0.0};
  const double v[6] = {0.0, -1.0, 0.0, 0.0, 0.0, 0.0};
  std::vector<std::vector<float>> rows;
  for (size_t i = 0; i < n; ++i) {
    const double ai = a(rng), bi = b(rng);
    std::vector<float> row(6);
    for (int c = 0; c < 6; ++c) row[c] = static_cast<float>(2.0 + ai * u[c] + bi * v[c] + noise(rng));
    rows.push_back(row);
  }
  return rows;
}

TEST(EmbeddingPca, FindsTheAxesLargestFirstWithAFixedSign) {
  const auto rows = planeData(400, 1);
  const EmbeddingPca pca = EmbeddingPca::fit(rows, 2.0);
  EXPECT_EQ(pca.dimension(), 6);
  EXPECT_NEAR(pca.variances()(0), 9.0, 1.5);
  EXPECT_NEAR(pca.variances()(1), 1.0, 0.25);
  EXPECT_LT(pca.variances()(2), 1e-4);
  // The first axis is u (its largest entry, 0.8, is positive); the second is -v (v's largest
  // entry is -1), so v itself projects to -1 along it.
  std::vector<float> along_u(6, 2.f), along_v(6, 2.f);
  along_u[0] += 0.6f, along_u[2] += 0.8f;
  along_v[1] += -1.f;
  const std::vector<float> centre(6, 2.f);  // differences cancel the sample mean's offset
  const Eigen::Vector3d pu = pca.project(along_u) - pca.project(centre);
  const Eigen::Vector3d pv = pca.project(along_v) - pca.project(centre);
  const double unit = 2.0 / std::sqrt(pca.variances()(0));  // scale / first std
  EXPECT_NEAR(pu.x(), unit, 0.02 * unit);
  EXPECT_NEAR(pu.y(), 0.0, 0.02 * unit);
  EXPECT_NEAR(pv.y(), -unit, 0.02 * unit);
  EXPECT_NEAR(pv.x(), 0.0, 0.02 * unit);
  // Scaled so the first coordinate's standard deviation is `scale`.
  double sum2 = 0.0;
  for (const auto& r : rows) sum2 += std::pow(pca.project(r).x(), 2);
  EXPECT_NEAR(std::sqrt(sum2 / (rows.size() - 1)), 2.0, 1e-6);
}

TEST(EmbeddingPca, RefusesBadInput) {
  EXPECT_THROW(EmbeddingPca::fit({{1.f, 2.f}}), std::invalid_argument);
  EXPECT_THROW(EmbeddingPca::fit({{1.f, 2.f}, {1.f}}), std::invalid_argument);
  EXPECT_THROW(EmbeddingPca::fit({{1.f}, {2.f}}, 0.0), std::invalid_argument);
  const EmbeddingPca pca = EmbeddingPca::fit({{1.f, 2.f}, {3.f, 1.f}, {0.f, 0.f}});
  EXPECT_THROW(pca.project({1.f, 2.f, 3.f}), std::invalid_argument);
  // Fewer dimensions than 3: the missing axes are zero.
  EXPECT_DOUBLE_EQ(pca.project({3.f, 1.f}).z(), 0.0);
}

struct SceneFixture : ::testing::Test {
  void SetUp() override {
    const auto rows = planeData(6, 2);
    for (size_t i = 0; i < rows.size(); ++i) {
      real.push_back({"b/0/" + std::to_string(i), i < 4 ? "push" : "reach", rows[i]});
    }
    weights["b/0/0"] = {2.0, 3.0, true};
    weights["b/0/1"] = {1.0, 1.0, false};
    weights["b/0/2"] = {-1.0, -1.0, false};  // negative: no share of the sampling mass
    weights["b/0/4"] = {0.5, 1.0, true};
    // b/0/3 and b/0/5 have no record
    synthetic.push_back({"synthetic/0/0", "reach", rows[4]});
    synthetic.push_back({"synthetic/1/0", "pick", rows[0]});
    pca = EmbeddingPca::fit(rows);
  }
  std::vector<EmbeddingFeature> real, synthetic;
  std::map<std::string, SampleWeight> weights;
  std::optional<EmbeddingPca> pca;
};

TEST_F(SceneFixture, JoinsFeaturesWeightsAndTasks) {
  const EmbeddingScene scene = buildEmbeddingScene(*pca, real, weights, synthetic);
  EXPECT_EQ(scene.tasks, (std::vector<std::string>{"push", "reach", "pick"}));
  ASSERT_EQ(scene.real.size(), 6u);
  ASSERT_EQ(scene.elites.size(), 2u);
  ASSERT_EQ(scene.synthetic.size(), 2u);
  EXPECT_EQ(scene.unweighted, 2u);
  EXPECT_FLOAT_EQ(scene.real[0].weight, 3.f);
  EXPECT_FLOAT_EQ(scene.real[0].base_score, 2.f);
  EXPECT_TRUE(scene.real[0].elite);
  EXPECT_FLOAT_EQ(scene.real[3].weight, 0.f);
  EXPECT_EQ(scene.real[4].task, 1u);
  EXPECT_EQ(scene.synthetic[1].task, 2u);
  // The same PCA for both sides: a synthetic copy of a real sample lands on it.
  EXPECT_TRUE(scene.synthetic[0].position.isApprox(scene.real[4].position));
  ASSERT_EQ(scene.task_weights.size(), 3u);
  const TaskWeight& push = scene.task_weights[0];
  EXPECT_EQ(push.samples, 4u);
  EXPECT_EQ(push.elites, 1u);
  EXPECT_DOUBLE_EQ(push.weight_sum, 3.0);
  EXPECT_DOUBLE_EQ(push.positive_share, 4.0 / 5.0);  // (3 + 1) of (3 + 1 + 1)
  EXPECT_DOUBLE_EQ(push.mean_base_score, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(scene.task_weights[1].positive_share, 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(scene.task_weights[2].positive_share, 0.0);
}

TEST_F(SceneFixture, CloudCarriesWeightBaseScoreAndTask) {
  const EmbeddingScene scene = buildEmbeddingScene(*pca, real, weights, synthetic);
  std_msgs::Header header;
  header.frame_id = "embedding";
  const sensor_msgs::PointCloud2 cloud = embeddingCloud(scene.real, header);
  EXPECT_EQ(cloud.header.frame_id, "embedding");
  EXPECT_EQ(cloud.width, 6u);
  EXPECT_EQ(cloud.height, 1u);
  std::vector<std::string> names;
  for (const auto& f : cloud.fields) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"x", "y", "z", "intensity", "weight", "base_score",
                                             "task"}));
  EXPECT_EQ(cloud.fields.back().datatype, sensor_msgs::PointField::UINT32);
  EXPECT_EQ(cloud.data.size(), 6u * cloud.point_step);
  sensor_msgs::PointCloud2ConstIterator<float> x(cloud, "x"), intensity(cloud, "intensity"),
      weight(cloud, "weight"), base(cloud, "base_score");
  sensor_msgs::PointCloud2ConstIterator<uint32_t> task(cloud, "task");
  for (size_t i = 0; i < 6; ++i, ++x, ++intensity, ++weight, ++base, ++task) {
    EXPECT_FLOAT_EQ(*x, scene.real[i].position.x());
    EXPECT_FLOAT_EQ(*intensity, scene.real[i].weight) << "intensity = weight";
    EXPECT_FLOAT_EQ(*weight, scene.real[i].weight);
    EXPECT_FLOAT_EQ(*base, scene.real[i].base_score);
    EXPECT_EQ(*task, scene.real[i].task);
  }
  EXPECT_EQ(embeddingCloud({}, header).width, 0u);
}

TEST_F(SceneFixture, BarsAndSummaryPerTask) {
  const EmbeddingScene scene = buildEmbeddingScene(*pca, real, weights, synthetic);
  std_msgs::Header header;
  const auto bars = taskWeightBars(scene, header, 2.0);
  ASSERT_EQ(bars.markers.size(), 6u);  // a bar and a label per task
  EXPECT_EQ(bars.markers[0].type, visualization_msgs::Marker::CUBE);
  EXPECT_DOUBLE_EQ(bars.markers[0].scale.z, 1.6);  // 0.8 of 2.0
  EXPECT_DOUBLE_EQ(bars.markers[2].scale.z, 0.4);
  EXPECT_EQ(bars.markers[1].type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(bars.markers[1].text, "push 80% (1 elites)");
  EXPECT_NE(bars.markers[0].id, bars.markers[2].id);
  const auto summary = taskWeightSummary(scene, header);
  EXPECT_EQ(summary.tasks, scene.tasks);
  EXPECT_EQ(summary.samples, (std::vector<uint32_t>{4, 2, 0}));
  EXPECT_EQ(summary.elites, (std::vector<uint32_t>{1, 1, 0}));
  EXPECT_DOUBLE_EQ(summary.positive_share[0], 0.8);
}

}  // namespace
}  // namespace ftncfm::bringup
