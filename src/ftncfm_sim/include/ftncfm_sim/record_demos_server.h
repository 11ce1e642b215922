// ROS front of the DemoRecorder: the RecordDemos action (feedback, cancel), the ListTasks service,
// a live camera topic and a latched status topic. Parameters: config/record_demos.yaml.
#pragma once

#include <ftncfm_msgs/ListTasks.h>
#include <ftncfm_msgs/RecordDemosAction.h>
#include <ros/ros.h>

#include <string>

#include "ftncfm_sim/demo_recorder.h"
#include "ftncfm_ros/job_action_server.h"

namespace ftncfm {
namespace sim {

struct RecordDemosParams {
  DemoRecorderParams recorder;
  std::string default_output_dir;  // used when a goal's output_dir is empty
  bool publish_frames = true;      // republish recorded frames on ~camera/image_raw

  // Reads the private parameters of nh; throws std::invalid_argument on bad values.
  static RecordDemosParams loadFromROS(const ros::NodeHandle& nh);
};

class RecordDemosServer {
 public:
  RecordDemosServer(ros::NodeHandle& private_nh, const RecordDemosParams& params);

 private:
  ftncfm_msgs::RecordDemosResult run(const ftncfm_msgs::RecordDemosGoal& goal,
                                     const ProgressSink& progress, const CancelToken& cancel);
  bool listTasks(ftncfm_msgs::ListTasks::Request& req, ftncfm_msgs::ListTasks::Response& res);

  RecordDemosParams params_;
  ros::Publisher frames_;
  ros::ServiceServer list_tasks_;
  ftncfm_ros::JobActionServer<ftncfm_msgs::RecordDemosAction> server_;
};

}  // namespace sim
}  // namespace ftncfm
