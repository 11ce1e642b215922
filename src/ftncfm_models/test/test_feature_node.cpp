// feature_node end to end against the library's PolicyModel::features() in this process.
#include <ftncfm_msgs/ComputeFeaturesAction.h>
#include <ftncfm_msgs/FeatureChunk.h>
#include <ftncfm_msgs/GetFeatureChunk.h>

#include <map>
#include <mutex>
#include <set>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_ros/test_support/action_test_client.h"

namespace ftncfm::models {
namespace {

namespace fs = std::filesystem;
using FeatureClient = test::ActionTestClient<ftncfm_msgs::ComputeFeaturesAction>;

constexpr uint32_t kChunkSize = 5;

struct ChunkCollector {
  std::mutex mutex;
  std::vector<ftncfm_msgs::FeatureChunk> chunks;
  void add(const ftncfm_msgs::FeatureChunk::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    chunks.push_back(*msg);
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return chunks.size();
  }
};

void expectSameChunk(const ftncfm_msgs::FeatureChunk& a, const ftncfm_msgs::FeatureChunk& b) {
  EXPECT_EQ(a.header.stamp, b.header.stamp);
  EXPECT_EQ(a.dataset_id, b.dataset_id);
  EXPECT_EQ(a.model_id, b.model_id);
  EXPECT_EQ(a.chunk_index, b.chunk_index);
  EXPECT_EQ(a.chunk_count, b.chunk_count);
  EXPECT_EQ(a.total_samples, b.total_samples);
  EXPECT_EQ(a.dimension, b.dimension);
  ASSERT_EQ(a.features.size(), b.features.size());
  for (size_t i = 0; i < a.features.size(); ++i) {
    EXPECT_EQ(a.features[i].id.bag, b.features[i].id.bag);
    EXPECT_EQ(a.features[i].id.episode, b.features[i].id.episode);
    EXPECT_EQ(a.features[i].id.step, b.features[i].id.step);
    EXPECT_EQ(a.features[i].task, b.features[i].task);
    EXPECT_EQ(a.features[i].h, b.features[i].h);
  }
}

TEST(FeatureNode, PublishesEverySampleOnceAndServesTheSameChunks) {
  ros::NodeHandle nh;
  const std::string dir = test::scratchDir("feature_node");
  const auto files = test::writeModelFixture(dir);
  const Dataset data = test::tinyTwoTaskDataset();
  const PolicyModel model = PolicyModel::load(files.model_path);
  std::vector<size_t> all(data.samples.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  const auto expected = model.features(data, all);
  const uint32_t dimension =
      static_cast<uint32_t>(model.config().d_model + model.config().action_dim);
  const uint32_t chunk_count = static_cast<uint32_t>((all.size() + kChunkSize - 1) / kChunkSize);

  auto service = nh.serviceClient<ftncfm_msgs::GetFeatureChunk>("/feature_node/get_feature_chunk");
  ASSERT_TRUE(service.waitForExistence(ros::Duration(30.0)));
  ftncfm_msgs::GetFeatureChunk before;
  ASSERT_TRUE(service.call(before));
  EXPECT_FALSE(before.response.success);
  EXPECT_NE(before.response.error.find("no feature set"), std::string::npos);

  ChunkCollector published;
  auto sub = nh.subscribe<ftncfm_msgs::FeatureChunk>("/feature_node/features", 1000,
                                                     &ChunkCollector::add, &published);
  ASSERT_TRUE(test::waitUntil([&] { return sub.getNumPublishers() > 0; }, 10.0));

  FeatureClient client("/feature_node/compute_features");
  ASSERT_TRUE(client.connect(30.0));
  ftncfm_msgs::ComputeFeaturesGoal goal;
  goal.dataset_path = files.dataset_path;
  goal.model_path = files.model_path;
  goal.chunk_size = kChunkSize;
  // The subscriber counts the publisher before the node has accepted the connection: a warm-up
  // run whose chunks arrive proves it has, then the collection starts empty.
  // Messages of one connection arrive in order, so after the warm-up's last chunk none of it is
  // still in flight.
  const auto last_chunk_arrived = [&] {
    std::lock_guard<std::mutex> lock(published.mutex);
    return !published.chunks.empty() && published.chunks.back().chunk_index == chunk_count - 1;
  };
  ASSERT_TRUE(test::waitUntil(
      [&] {
        EXPECT_EQ(client.run(goal, 30.0), actionlib::SimpleClientGoalState::SUCCEEDED);
        return test::waitUntil(last_chunk_arrived, 2.0);
      },
      30.0));
  {
    std::lock_guard<std::mutex> lock(published.mutex);
    published.chunks.clear();
  }
  ASSERT_EQ(client.run(goal, 30.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client.result()->error;
  const auto result = client.result();
  EXPECT_EQ(result->chunk_count, chunk_count);
  EXPECT_EQ(result->total_samples, all.size());
  EXPECT_EQ(result->dimension, dimension);
  EXPECT_EQ(result->dataset_id, readDatasetCacheInfo(files.dataset_path).id);
  EXPECT_EQ(result->model_id, fileChecksum(files.model_path));

  ASSERT_TRUE(test::waitUntil([&] { return published.size() >= chunk_count; }, 10.0))
      << published.size() << " of " << chunk_count << " chunks arrived";
  std::vector<ftncfm_msgs::FeatureChunk> chunks;
  {
    std::lock_guard<std::mutex> lock(published.mutex);
    chunks = published.chunks;
  }
  EXPECT_EQ(chunks.size(), chunk_count);
  std::map<std::string, size_t> index_of;
  for (size_t i = 0; i < data.samples.size(); ++i) index_of[data.samples[i].id.str()] = i;
  std::set<uint32_t> chunk_indices;
  std::set<size_t> seen;
  for (const auto& chunk : chunks) {
    EXPECT_TRUE(chunk_indices.insert(chunk.chunk_index).second) << "chunk twice";
    EXPECT_EQ(chunk.chunk_count, chunk_count);
    EXPECT_EQ(chunk.total_samples, all.size());
    EXPECT_EQ(chunk.dimension, dimension);
    EXPECT_EQ(chunk.dataset_id, result->dataset_id);
    EXPECT_EQ(chunk.model_id, result->model_id);
    EXPECT_EQ(chunk.header.stamp, chunks.front().header.stamp);  // one set, one stamp
    for (const auto& f : chunk.features) {
      const SampleId id{f.id.bag, f.id.episode, f.id.step};
      ASSERT_EQ(index_of.count(id.str()), 1u) << id.str();
      const size_t index = index_of[id.str()];
      EXPECT_TRUE(seen.insert(index).second) << id.str() << " twice";
      EXPECT_EQ(f.task, data.samples[index].task);
      ASSERT_EQ(f.h.size(), dimension);
      for (size_t k = 0; k < dimension; ++k) {
        EXPECT_NEAR(f.h[k], expected[index][k], 1e-6) << id.str() << " " << k;
      }
    }
  }
  EXPECT_EQ(seen.size(), all.size());

  for (const auto& chunk : chunks) {
    ftncfm_msgs::GetFeatureChunk call;
    call.request.chunk_index = chunk.chunk_index;
    ASSERT_TRUE(service.call(call));
    ASSERT_TRUE(call.response.success) << call.response.error;
    expectSameChunk(call.response.chunk, chunk);
  }
  ftncfm_msgs::GetFeatureChunk beyond;
  beyond.request.chunk_index = chunk_count;
  ASSERT_TRUE(service.call(beyond));
  EXPECT_FALSE(beyond.response.success);
  EXPECT_NE(beyond.response.error.find("chunk_count"), std::string::npos);

  // A late subscriber gets only the latched last chunk, which tells it chunk_count.
  ChunkCollector late;
  auto late_sub = nh.subscribe<ftncfm_msgs::FeatureChunk>("/feature_node/features", 10,
                                                          &ChunkCollector::add, &late);
  ASSERT_TRUE(test::waitUntil([&] { return late.size() > 0; }, 10.0));
  std::lock_guard<std::mutex> late_lock(late.mutex);
  ASSERT_EQ(late.chunks.size(), 1u);
  EXPECT_EQ(late.chunks[0].chunk_index, chunk_count - 1);
  EXPECT_EQ(late.chunks[0].chunk_count, chunk_count);
  fs::remove_all(dir);
}

TEST(FeatureNode, BadGoalAbortsWithTheError) {
  FeatureClient client("/feature_node/compute_features");
  ASSERT_TRUE(client.connect(30.0));
  ftncfm_msgs::ComputeFeaturesGoal goal;
  goal.dataset_path = "/nonexistent/features.ftncfmds";
  goal.model_path = "/nonexistent/model.ckpt";
  EXPECT_EQ(client.run(goal, 30.0), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_NE(client.result()->error.find("/nonexistent/features.ftncfmds"), std::string::npos)
      << client.result()->error;
}

}  // namespace
}  // namespace ftncfm::models

int main(int argc, char** argv) {
  return ftncfm::test::runNodeTests(argc, argv, "test_feature_node");
}
