// The embedding scene as ROS messages for rviz (docs/rviz.md): clouds with x, y, z, intensity
// (= weight), weight, base_score (float32) and task (uint32) fields; per-task weight bars with
// labels; the stamped per-task summary for rqt_plot.
#pragma once

#include <ftncfm_msgs/TaskWeightSummary.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include <vector>

#include "ftncfm_bringup/embedding_scene.h"

namespace ftncfm::bringup {

sensor_msgs::PointCloud2 embeddingCloud(const std::vector<EmbeddingPoint>& points,
                                        const std_msgs::Header& header);

// One bar per task (a cube of height positive_share * max_height, side by side along -y below the
// cloud, coloured like rviz's intensity rainbow of the task index) and its label with the share.
visualization_msgs::MarkerArray taskWeightBars(const EmbeddingScene& scene,
                                               const std_msgs::Header& header, double max_height);

ftncfm_msgs::TaskWeightSummary taskWeightSummary(const EmbeddingScene& scene,
                                                 const std_msgs::Header& header);

}  // namespace ftncfm::bringup
