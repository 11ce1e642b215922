// embedding_node over ROS (embedding.test): a feature set in two chunks (the first only from the
// GetFeatureChunk service, as a late subscriber of feature_node's latched topic gets it), weight
// records and synthetic features give latched clouds with the documented fields and sizes, the
// bars and the per-task summary; the PCA stays as fitted when new synthetic features arrive.
#include <ftncfm_msgs/FeatureChunk.h>
#include <ftncfm_msgs/GetFeatureChunk.h>
#include <ftncfm_msgs/InfluenceRecordArray.h>
#include <ftncfm_msgs/TaskWeightSummary.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace {

ftncfm_msgs::FeatureVector feature(const std::string& bag, uint32_t step, const std::string& task,
                                   float a, float b) {
  ftncfm_msgs::FeatureVector f;
  f.id.bag = bag;
  f.id.step = step;
  f.task = task;
  f.h = {a, b, 0.5f * a - b, 1.f};
  return f;
}

ftncfm_msgs::FeatureChunk chunk(uint32_t index, const ros::Time& stamp) {
  ftncfm_msgs::FeatureChunk c;
  c.header.stamp = stamp;
  c.chunk_index = index;
  c.chunk_count = 2;
  c.total_samples = 8;
  c.dimension = 4;
  for (uint32_t i = 0; i < 4; ++i) {
    const uint32_t step = index * 4 + i;
    c.features.push_back(feature("demo", step, step < 5 ? "push" : "reach",
                                 static_cast<float>(step), static_cast<float>(step % 3)));
  }
  return c;
}

template <class Message>
struct Latest {
  std::mutex mutex;
  typename Message::ConstPtr message;
  ros::Subscriber subscriber;
  Latest(ros::NodeHandle& nh, const std::string& topic) {
    subscriber = nh.subscribe<Message>(topic, 5, [this](const typename Message::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex);
      message = m;
    });
  }
  typename Message::ConstPtr waitFor(const std::function<bool(const Message&)>& good) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (message && good(*message)) return message;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return nullptr;
  }
};

std::vector<float> column(const sensor_msgs::PointCloud2& cloud, const std::string& name) {
  for (const auto& field : cloud.fields) {
    if (field.name != name) continue;
    std::vector<float> values;
    for (uint32_t i = 0; i < cloud.width; ++i) {
      const uint8_t* at = &cloud.data[i * cloud.point_step + field.offset];
      if (field.datatype == sensor_msgs::PointField::UINT32) {
        uint32_t v;
        std::memcpy(&v, at, 4);
        values.push_back(static_cast<float>(v));
      } else {
        float v;
        std::memcpy(&v, at, 4);
        values.push_back(v);
      }
    }
    return values;
  }
  ADD_FAILURE() << "no field " << name;
  return {};
}

TEST(EmbeddingNode, PublishesTheWeightedEmbeddingElitesAndSyntheticSamples) {
  ros::NodeHandle nh;
  const ros::Time stamp(100.0);
  // A stand-in feature_node: the service serves both chunks, the latched topic holds the last.
  ros::ServiceServer service = nh.advertiseService<ftncfm_msgs::GetFeatureChunk::Request,
                                                   ftncfm_msgs::GetFeatureChunk::Response>(
      "/fake_feature_node/get_feature_chunk", [&](auto& req, auto& res) {
        res.success = req.chunk_index < 2;
        if (res.success) res.chunk = chunk(req.chunk_index, stamp);
        return true;
      });
  Latest<sensor_msgs::PointCloud2> embedding(nh, "/embedding_node/embedding"),
      elites(nh, "/embedding_node/elites"), synthetic(nh, "/embedding_node/synthetic");
  Latest<visualization_msgs::MarkerArray> bars(nh, "/embedding_node/task_weight_bars");
  Latest<ftncfm_msgs::TaskWeightSummary> summary(nh, "/embedding_node/task_weights");

  ros::Publisher features_pub =
      nh.advertise<ftncfm_msgs::FeatureChunk>("/fake_feature_node/features", 1, true);
  features_pub.publish(chunk(1, stamp));
  const auto first = embedding.waitFor([](const auto& c) { return c.width == 8; });
  ASSERT_TRUE(first) << "no cloud of the 8 real samples";
  std::vector<std::string> names;
  for (const auto& f : first->fields) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"x", "y", "z", "intensity", "weight", "base_score",
                                             "task"}));
  EXPECT_EQ(first->header.frame_id, "embedding");
  const std::vector<float> x_before = column(*first, "x");

  ftncfm_msgs::InfluenceRecordArray records;
  for (uint32_t step = 0; step < 8; ++step) {
    ftncfm_msgs::InfluenceRecord r;
    r.id.bag = "demo";
    r.id.step = step;
    r.task = step < 5 ? "push" : "reach";
    r.base_score = step;
    r.elite = step == 4 || step == 7;
    r.refined_weight = r.elite ? 2.0 * step : step;
    records.records.push_back(r);
  }
  ros::Publisher records_pub =
      nh.advertise<ftncfm_msgs::InfluenceRecordArray>("/fake_contrast_node/records", 1, true);
  records_pub.publish(records);
  const auto weighted = embedding.waitFor([](const auto& c) {
    const auto w = column(c, "weight");
    return w.size() == 8 && w[4] == 8.f;
  });
  ASSERT_TRUE(weighted) << "the records did not reach the cloud";
  EXPECT_EQ(column(*weighted, "intensity"), column(*weighted, "weight"));
  EXPECT_FLOAT_EQ(column(*weighted, "base_score")[7], 7.f);
  EXPECT_FLOAT_EQ(column(*weighted, "task")[6], 1.f);
  EXPECT_TRUE(elites.waitFor([](const auto& c) { return c.width == 2; })) << "2 elites";

  ftncfm_msgs::FeatureChunk coreset;
  coreset.header.stamp = ros::Time(200.0);
  coreset.chunk_count = 1;
  coreset.dimension = 4;
  coreset.features = {feature("synthetic", 0, "push", 1.f, 1.f),
                      feature("synthetic", 1, "reach", 6.f, 0.f), feature("synthetic", 2, "reach", 7.f, 1.f)};
  ros::Publisher synthetic_pub =
      nh.advertise<ftncfm_msgs::FeatureChunk>("/fake_coreset/features", 1, true);
  synthetic_pub.publish(coreset);
  const auto synth = synthetic.waitFor([](const auto& c) { return c.width == 3; });
  ASSERT_TRUE(synth) << "no cloud of the 3 synthetic samples";
  const auto after = embedding.waitFor([](const auto&) { return true; });
  EXPECT_EQ(column(*after, "x"), x_before) << "the PCA was fitted once, on the real samples";

  const auto summary_msg = summary.waitFor([](const auto& s) { return s.tasks.size() == 2; });
  ASSERT_TRUE(summary_msg);
  EXPECT_EQ(summary_msg->samples, (std::vector<uint32_t>{5, 3}));
  EXPECT_EQ(summary_msg->elites, (std::vector<uint32_t>{1, 1}));
  // push: 0+1+2+3+8 = 14, reach: 5+6+14 = 25
  EXPECT_NEAR(summary_msg->positive_share[0], 14.0 / 39.0, 1e-12);
  const auto bars_msg = bars.waitFor([](const auto& b) { return b.markers.size() == 4; });
  EXPECT_TRUE(bars_msg) << "a bar and a label per task";
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "test_embedding_node");
  ::testing::InitGoogleTest(&argc, argv);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
