#include "ftncfm_sim/record_demos_server.h"

#include <sensor_msgs/Image.h>

#include <stdexcept>

#include "ftncfm_ros/conversions.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace sim {

RecordDemosParams RecordDemosParams::loadFromROS(const ros::NodeHandle& nh) {
  RecordDemosParams p;
  nh.param("image_width", p.recorder.render.width, p.recorder.render.width);
  nh.param("image_height", p.recorder.render.height, p.recorder.render.height);
  nh.param<std::string>("render_backend", p.recorder.render.backend, p.recorder.render.backend);
  nh.param<std::string>("compression", p.recorder.bag.compression, p.recorder.bag.compression);
  nh.param<std::string>("image_format", p.recorder.bag.image_format, p.recorder.bag.image_format);
  nh.param("jpeg_quality", p.recorder.bag.jpeg_quality, p.recorder.bag.jpeg_quality);
  nh.param("action_noise", p.recorder.action_noise, p.recorder.action_noise);
  int factor = static_cast<int>(p.recorder.max_attempts_factor);
  nh.param("max_attempts_factor", factor, factor);
  nh.param<std::string>("default_output_dir", p.default_output_dir, "demos");
  nh.param("publish_frames", p.publish_frames, p.publish_frames);
  if (p.recorder.render.width <= 0 || p.recorder.render.height <= 0) {
    throw std::invalid_argument("image_width and image_height must be positive");
  }
  if (factor <= 0) throw std::invalid_argument("max_attempts_factor must be positive");
  p.recorder.max_attempts_factor = static_cast<uint32_t>(factor);
  return p;
}

RecordDemosServer::RecordDemosServer(ros::NodeHandle& private_nh, const RecordDemosParams& params)
    : params_(params),
      frames_(private_nh.advertise<sensor_msgs::Image>("camera/image_raw", 1)),
      list_tasks_(private_nh.advertiseService("list_tasks", &RecordDemosServer::listTasks, this)),
      server_(private_nh, "record_demos",
              [this](const auto& goal, const auto& progress, const auto& cancel) {
                return run(goal, progress, cancel);
              }) {
  DemoRecorder check(params_.recorder);  // fail at start-up, not at the first goal, on bad params
  (void)check;
}

ftncfm_msgs::RecordDemosResult RecordDemosServer::run(const ftncfm_msgs::RecordDemosGoal& goal,
                                                      const ProgressSink& progress,
                                                      const CancelToken& cancel) {
  DemoRecorderParams recorder_params = params_.recorder;
  if (!goal.compression.empty()) recorder_params.bag.compression = goal.compression;
  if (!goal.image_format.empty()) recorder_params.bag.image_format = goal.image_format;
  const DemoRecorder recorder(recorder_params);

  RecordRequest request;
  request.tasks = goal.tasks;
  request.episodes_per_task = goal.episodes_per_task;
  request.seed = goal.seed;
  request.output_dir = goal.output_dir.empty() ? params_.default_output_dir : goal.output_dir;

  const auto on_frame = [this](const Image& image) {
    if (!params_.publish_frames || frames_.getNumSubscribers() == 0) return;
    frames_.publish(ftncfm_ros::toRos(image, ros::Time::now(), "camera"));
  };
  const RecordOutcome outcome = recorder.record(request, progress, cancel, on_frame);
  ftncfm_msgs::RecordDemosResult result;
  result.bags = outcome.bags;
  result.episodes_recorded = outcome.episodes_recorded;
  result.expert_failures = outcome.expert_failures;
  return result;
}

bool RecordDemosServer::listTasks(ftncfm_msgs::ListTasks::Request&,
                                  ftncfm_msgs::ListTasks::Response& res) {
  for (const TaskInfo& task : taskRegistry()) {
    res.names.push_back(task.name);
    res.families.push_back(task.family);
    res.instructions.push_back(task.canonicalInstruction());
  }
  return true;
}

}  // namespace sim
}  // namespace ftncfm
