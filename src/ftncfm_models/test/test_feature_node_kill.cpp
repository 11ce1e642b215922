// Issue 15 item 6: feature_node killed (SIGKILL) in the middle of a ComputeFeatures goal and
// launched again. The node keeps its feature set in memory only (no file to leave half-written),
// so the relaunched node computes the same goal from the start: every chunk it serves equals the
// features of this process's PolicyModel bit for bit, every sample once. The test runs its own
// master and the node (twice).
#include <ftncfm_msgs/ComputeFeaturesAction.h>
#include <ftncfm_msgs/GetFeatureChunk.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "ftncfm_ros/test_support/own_master.h"

namespace ftncfm::models {
namespace {

using FeatureClient = test::ActionTestClient<ftncfm_msgs::ComputeFeaturesAction>;

TEST(FeatureNodeKill, ARelaunchedNodeComputesTheSameFeatures) {
  test::TempDir dir("feature_node_kill");
  // Large enough that the first goal is still running when its first progress arrives.
  const Dataset data = test::tinyDataset(/*episodes=*/400, /*steps=*/25, /*validation=*/4);
  const std::string dataset_path = dir.file("toy.ftncfmds");
  const std::string model_path = dir.file("model.ckpt");
  saveDatasetCache(data, dataset_path);
  const PolicyModel model =
      PolicyModel::forData(test::tinyModelConfig(), data, data.train_indices, 5);
  model.save(model_path);
  // The node's computation: chunks of the goal's chunk_size, one torch thread.
  constexpr size_t kChunk = 50;
  setTorchThreads(1);
  std::vector<std::vector<float>> expected;
  for (size_t begin = 0; begin < data.samples.size(); begin += kChunk) {
    std::vector<size_t> chunk;
    for (size_t i = begin; i < std::min(data.samples.size(), begin + kChunk); ++i) {
      chunk.push_back(i);
    }
    for (auto& h : model.features(data, chunk)) expected.push_back(std::move(h));
  }

  auto master = test::startOwnMaster(120.0);
  ASSERT_TRUE(master) << "no master";
  ros::start();
  ros::param::set("/feature_node/threads", 1);
  ftncfm_msgs::ComputeFeaturesGoal goal;
  goal.dataset_path = dataset_path;
  goal.model_path = model_path;
  goal.chunk_size = kChunk;
  {
    test::ChildGroup node({FEATURE_NODE_BIN});
    FeatureClient client("/feature_node/compute_features");
    ASSERT_TRUE(client.connect(60.0));
    client.send(goal);
    ASSERT_TRUE(client.waitForProgress("features", 1, 60.0));
    ASSERT_FALSE(client.state().isDone()) << "the goal ended before the kill";
    node.kill();
  }

  test::ChildGroup node({FEATURE_NODE_BIN});
  FeatureClient client("/feature_node/compute_features");
  ASSERT_TRUE(client.connect(60.0));
  ASSERT_EQ(client.run(goal, 120.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client.result()->error;
  const auto result = client.result();
  ASSERT_EQ(result->total_samples, data.samples.size());
  ros::NodeHandle nh;
  // Persistent, as a client fetching every chunk would be: one connection, not one per chunk.
  auto service = nh.serviceClient<ftncfm_msgs::GetFeatureChunk>("/feature_node/get_feature_chunk",
                                                                /*persistent=*/true);
  ASSERT_TRUE(service.waitForExistence(ros::Duration(30.0)));
  std::set<std::string> seen;
  size_t position = 0;
  for (uint32_t c = 0; c < result->chunk_count; ++c) {
    ftncfm_msgs::GetFeatureChunk call;
    call.request.chunk_index = c;
    ASSERT_TRUE(service.call(call))
        << "chunk " << c << (node.waitExit(0.0) ? ": the node has exited" : ": the node runs");
    ASSERT_TRUE(call.response.success) << call.response.error;
    for (const auto& f : call.response.chunk.features) {
      ASSERT_LT(position, expected.size());
      const SampleId id{f.id.bag, f.id.episode, f.id.step};
      EXPECT_EQ(id.str(), data.samples[position].id.str());
      EXPECT_TRUE(seen.insert(id.str()).second) << id.str() << " twice";
      EXPECT_EQ(f.h, expected[position]) << id.str();  // bit for bit
      ++position;
    }
  }
  EXPECT_EQ(position, data.samples.size());
}

}  // namespace
}  // namespace ftncfm::models

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_feature_node_kill");
}
