// contrast_node over ROS (issue 11 item 6): the RefineWeights action on a small recorded data set,
// cancel mid-run, the RenderCounterexample service's images, a goal that cannot run. The fixture
// is written here, into the folder the launch file gives the node (argv[1]), before any request.
#include <ftncfm_msgs/InfluenceRecordArray.h>
#include <ftncfm_msgs/RefineWeightsAction.h>
#include <ftncfm_msgs/RenderCounterexample.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <filesystem>
#include <mutex>
#include <string>

#include "contrast_fixture.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_influence/influence_results.h"
#include "ftncfm_influence/record_conversions.h"
#include "ftncfm_ros/test_support/action_test_client.h"

namespace ftncfm::contrast {
namespace {

using Client = ftncfm::test::ActionTestClient<ftncfm_msgs::RefineWeightsAction>;
using ftncfm::test::waitUntil;

std::string g_dir;
test::ContrastFixture g_fixture;

// The latest message of a topic, under a lock (callbacks come on the spinner thread).
template <class M>
class Latest {
 public:
  Latest(ros::NodeHandle& nh, const std::string& topic)
      : sub_(nh.subscribe<M>(topic, 1, [this](const typename M::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          latest_ = m;
        })) {}
  typename M::ConstPtr get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }

 private:
  mutable std::mutex mutex_;
  typename M::ConstPtr latest_;
  ros::Subscriber sub_;
};

ftncfm_msgs::RefineWeightsGoal goal(const std::string& output) {
  ftncfm_msgs::RefineWeightsGoal g;
  g.influence_path = g_fixture.influence_path;
  g.output_path = output;
  return g;
}

TEST(ContrastNode, RefinesTheElitesLatchesTheRecordsAndShowsTheImages) {
  ros::NodeHandle nh;
  Latest<ftncfm_msgs::InfluenceRecordArray> records(nh, "/contrast_node/records");
  Latest<sensor_msgs::Image> original(nh, "/contrast_node/original");
  Latest<sensor_msgs::Image> counterexample(nh, "/contrast_node/counterexample");
  Client client("/contrast_node/refine_weights");
  ASSERT_TRUE(client.connect(60.0));
  const std::string output = g_dir + "/refined.json";
  ASSERT_EQ(client.run(goal(output), 240.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client.result()->error;
  const auto result = client.result();
  EXPECT_TRUE(result->success);
  EXPECT_EQ(result->output_path, output);
  EXPECT_EQ(result->elites, g_fixture.elites);
  EXPECT_GT(result->scene_counterexamples, 0u);
  EXPECT_EQ(result->scene_counterexamples + result->language_counterexamples +
                result->unrefined_elites,
            result->elites);

  // The file and the latched topic hold the same refined records.
  const auto refined = influence::readInfluenceResults(output);
  EXPECT_TRUE(refined.contrast.refined);
  ASSERT_TRUE(waitUntil([&] { return records.get() != nullptr; }, 10.0));
  ASSERT_EQ(records.get()->records.size(), refined.records.size());
  size_t with_template = 0;
  for (size_t r = 0; r < refined.records.size(); ++r) {
    EXPECT_EQ(records.get()->records[r].refined_weight, refined.records[r].refined_weight);
    EXPECT_EQ(records.get()->records[r].delta, refined.records[r].delta);
    with_template += refined.records[r].counterexample_template.empty() ? 0 : 1;
  }
  EXPECT_EQ(with_template, result->scene_counterexamples + result->language_counterexamples);

  // Feedback counted the elites up to all of them; the last images are a pair of one size.
  EXPECT_TRUE(client.waitForFeedback(
      [&](const auto& f) {
        return !f.empty() && f.back().progress.stage == "refine";
      },
      10.0));
  uint32_t last = 0;
  for (const auto& f : client.feedback()) {
    if (f.progress.stage != "counterexamples") continue;
    EXPECT_GE(f.progress.done, last);
    last = f.progress.done;
  }
  EXPECT_EQ(last, result->elites);
  ASSERT_TRUE(waitUntil([&] { return original.get() && counterexample.get(); }, 10.0));
  EXPECT_EQ(original.get()->width, counterexample.get()->width);
  EXPECT_EQ(original.get()->encoding, "rgb8");
  EXPECT_NE(original.get()->data, counterexample.get()->data);
}

// Stage-1 records from the topic alone (InfluenceRecord carries no sample index): the same refined
// records as from the file.
TEST(ContrastNode, TakesTheStageOneRecordsFromTheTopicAlone) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<ftncfm_msgs::InfluenceRecordArray>("/test_influence_records", 1, true);
  const auto stage_one = influence::readInfluenceResults(g_fixture.influence_path);
  ftncfm_msgs::InfluenceRecordArray array;
  array.header.stamp = ros::Time::now();
  array.dataset_id = stage_one.dataset_id;
  array.model_id = stage_one.model_id;
  for (const auto& row : stage_one.records) array.records.push_back(influence::toRos(row));
  pub.publish(array);

  Client client("/contrast_node/refine_weights");
  ASSERT_TRUE(client.connect(60.0));
  ftncfm_msgs::RefineWeightsGoal from_topic = goal(g_dir + "/from_topic.json");
  from_topic.influence_path.clear();
  ASSERT_EQ(client.run(from_topic, 240.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client.result()->error;
  ASSERT_EQ(client.run(goal(g_dir + "/from_file.json"), 240.0),
            actionlib::SimpleClientGoalState::SUCCEEDED)
      << client.result()->error;
  const auto a = influence::readInfluenceResults(g_dir + "/from_topic.json");
  const auto b = influence::readInfluenceResults(g_dir + "/from_file.json");
  ASSERT_EQ(a.records.size(), b.records.size());
  for (size_t r = 0; r < a.records.size(); ++r) {
    EXPECT_EQ(a.records[r].sample_index, b.records[r].sample_index);
    EXPECT_EQ(a.records[r].refined_weight, b.records[r].refined_weight);
    EXPECT_EQ(a.records[r].counterexample_template, b.records[r].counterexample_template);
  }
}

TEST(ContrastNode, CancelMidRunWritesNothing) {
  Client client("/contrast_node/refine_weights");
  ASSERT_TRUE(client.connect(60.0));
  const std::string output = g_dir + "/cancelled.json";
  client.send(goal(output));
  ASSERT_TRUE(client.waitForFeedback(
      [](const auto& f) {
        return !f.empty() && f.back().progress.stage == "counterexamples" &&
               f.back().progress.done >= 1;
      },
      120.0));
  client.client().cancelGoal();
  ASSERT_TRUE(client.wait(60.0));
  EXPECT_EQ(client.state(), actionlib::SimpleClientGoalState::PREEMPTED);
  EXPECT_FALSE(client.result()->success);
  EXPECT_FALSE(std::filesystem::exists(output));
}

TEST(ContrastNode, ServiceRendersTheOriginalAndItsCounterexample) {
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::service::waitForService("/contrast_node/render_counterexample", 60000));
  const Dataset data = loadDatasetCache(g_fixture.dataset_path);
  const Sample& s = data.samples[data.train_indices[5]];
  ftncfm_msgs::RenderCounterexample srv;
  srv.request.id.bag = s.id.bag;
  srv.request.id.episode = s.id.episode;
  srv.request.id.step = s.id.step;
  srv.request.template_name = "";
  ASSERT_TRUE(ros::service::call("/contrast_node/render_counterexample", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.error;
  EXPECT_EQ(srv.response.original.width, static_cast<uint32_t>(s.obs.image.width));
  EXPECT_EQ(srv.response.original.data, s.obs.image.rgb);
  EXPECT_EQ(srv.response.image.width, srv.response.original.width);
  EXPECT_NE(srv.response.image.data, srv.response.original.data);
  EXPECT_FALSE(srv.response.template_used.empty());
  EXPECT_EQ(srv.response.instruction, s.obs.instruction);
  EXPECT_NE(srv.response.parse.find(s.obs.instruction), std::string::npos);

  srv.request.id.bag = "no_such.bag";
  ASSERT_TRUE(ros::service::call("/contrast_node/render_counterexample", srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.error.find("no_such.bag"), std::string::npos) << srv.response.error;
}

TEST(ContrastNode, AGoalThatCannotRunIsAbortedWithTheReason) {
  Client client("/contrast_node/refine_weights");
  ASSERT_TRUE(client.connect(60.0));
  ftncfm_msgs::RefineWeightsGoal g = goal(g_dir + "/bad.json");
  g.override_beta = true;
  g.beta = -1.0;
  EXPECT_EQ(client.run(g, 60.0), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_NE(client.result()->error.find("beta"), std::string::npos) << client.result()->error;
}

}  // namespace
}  // namespace ftncfm::contrast

int main(int argc, char** argv) {
  // rostest appends its own arguments after the launch file's: the folder comes first.
  if (argc < 2) {
    std::fprintf(stderr, "usage: test_contrast_node FIXTURE_DIR\n");
    return 2;
  }
  ftncfm::contrast::g_dir = argv[1];
  std::filesystem::remove_all(ftncfm::contrast::g_dir);
  ftncfm::contrast::g_fixture = ftncfm::contrast::test::writeContrastFixture(ftncfm::contrast::g_dir);
  const int failed = ftncfm::test::runNodeTests(argc, argv, "test_contrast_node");
  std::filesystem::remove_all(ftncfm::contrast::g_dir);  // the node has what it needs in memory
  return failed;
}
