#include "ftncfm_bringup/embedding_messages.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <algorithm>
#include <cstdio>

namespace ftncfm::bringup {

sensor_msgs::PointCloud2 embeddingCloud(const std::vector<EmbeddingPoint>& points,
                                        const std_msgs::Header& header) {
  using sensor_msgs::PointField;
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header;
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2Fields(7, "x", 1, PointField::FLOAT32, "y", 1, PointField::FLOAT32, "z", 1,
                                PointField::FLOAT32, "intensity", 1, PointField::FLOAT32, "weight",
                                1, PointField::FLOAT32, "base_score", 1, PointField::FLOAT32,
                                "task", 1, PointField::UINT32);
  modifier.resize(points.size());
  cloud.height = 1;
  cloud.width = static_cast<uint32_t>(points.size());
  cloud.is_dense = true;
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z"),
      intensity(cloud, "intensity"), weight(cloud, "weight"), base_score(cloud, "base_score");
  sensor_msgs::PointCloud2Iterator<uint32_t> task(cloud, "task");
  for (const EmbeddingPoint& p : points) {
    *x = p.position.x();
    *y = p.position.y();
    *z = p.position.z();
    *intensity = p.weight;
    *weight = p.weight;
    *base_score = p.base_score;
    *task = p.task;
    ++x, ++y, ++z, ++intensity, ++weight, ++base_score, ++task;
  }
  return cloud;
}

namespace {

// rviz's "Rainbow" colour of a value in [0, 1] (its getRainbowColor: low magenta-blue, high red),
// so a bar matches its task's points when a cloud is coloured by the task channel.
std_msgs::ColorRGBA rainbow(double value) {
  const double h = std::min(1.0, std::max(0.0, value)) * 5.0 + 1.0;
  const int i = static_cast<int>(h);
  double f = h - i;
  if (!(i & 1)) f = 1.0 - f;
  const double n = 1.0 - f;
  double r = 1, g = n, b = 0;
  if (i <= 1) r = n, g = 0, b = 1;
  else if (i == 2) r = 0, g = n, b = 1;
  else if (i == 3) r = 0, g = 1, b = n;
  else if (i == 4) r = n, g = 1, b = 0;
  std_msgs::ColorRGBA color;
  color.r = static_cast<float>(r);
  color.g = static_cast<float>(g);
  color.b = static_cast<float>(b);
  color.a = 1.0f;
  return color;
}

}  // namespace

visualization_msgs::MarkerArray taskWeightBars(const EmbeddingScene& scene,
                                               const std_msgs::Header& header, double max_height) {
  visualization_msgs::MarkerArray bars;
  const double spacing = 1.6, side = 0.3, y0 = -3.0;  // m: room for each label
  const size_t n = scene.task_weights.size();
  for (size_t t = 0; t < n; ++t) {
    const TaskWeight& task = scene.task_weights[t];
    const double height = std::max(1e-3, task.positive_share * max_height);
    visualization_msgs::Marker bar;
    bar.header = header;
    bar.ns = "task_weight_bars";
    bar.id = static_cast<int>(t);
    bar.type = visualization_msgs::Marker::CUBE;
    bar.action = visualization_msgs::Marker::ADD;
    bar.pose.position.x = (static_cast<double>(t) - 0.5 * (n - 1)) * spacing;
    bar.pose.position.y = y0;
    bar.pose.position.z = 0.5 * height;
    bar.pose.orientation.w = 1.0;
    bar.scale.x = bar.scale.y = side;
    bar.scale.z = height;
    bar.color = rainbow(n > 1 ? static_cast<double>(t) / (n - 1) : 0.0);
    bars.markers.push_back(bar);

    visualization_msgs::Marker label = bar;
    label.ns = "task_weight_labels";
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.pose.position.z = height + 0.15;
    label.scale.x = label.scale.y = 0.0;
    label.scale.z = 0.12;
    label.color.r = label.color.g = label.color.b = label.color.a = 1.0f;
    char text[256];
    std::snprintf(text, sizeof(text), "%s %.0f%% (%u elites)", task.task.c_str(),
                  100.0 * task.positive_share, task.elites);
    label.text = text;
    bars.markers.push_back(label);
  }
  return bars;
}

ftncfm_msgs::TaskWeightSummary taskWeightSummary(const EmbeddingScene& scene,
                                                 const std_msgs::Header& header) {
  ftncfm_msgs::TaskWeightSummary summary;
  summary.header = header;
  for (const TaskWeight& task : scene.task_weights) {
    summary.tasks.push_back(task.task);
    summary.samples.push_back(task.samples);
    summary.elites.push_back(task.elites);
    summary.weight_sum.push_back(task.weight_sum);
    summary.positive_share.push_back(task.positive_share);
    summary.mean_base_score.push_back(task.mean_base_score);
  }
  return summary;
}

}  // namespace ftncfm::bringup
