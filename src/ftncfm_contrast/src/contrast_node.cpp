#include "ftncfm_contrast/contrast_node.h"

#include <ros/package.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "ftncfm_contrast/contrast_params.h"
#include "ftncfm_influence/influence_results.h"
#include "ftncfm_influence/record_conversions.h"
#include "ftncfm_ros/conversions.h"
#include "ftncfm_ros/parameter.h"

namespace ftncfm::contrast {

namespace {

// The installed share folder's lexicon when the package is found (an installed node), else the
// source tree's (workspace tools and tests).
std::string installedLexiconDir() {
  const std::string share = ros::package::getPath("ftncfm_contrast");
  if (!share.empty() && std::filesystem::is_directory(share + "/data")) return share + "/data";
  return "";
}

ftncfm_msgs::InfluenceRecordArray toRos(const influence::InfluenceResults& results) {
  ftncfm_msgs::InfluenceRecordArray array;
  array.header.stamp = ros::Time::now();
  array.dataset_id = results.dataset_id;
  array.model_id = results.model_id;
  array.records.reserve(results.records.size());
  for (const auto& row : results.records) array.records.push_back(influence::toRos(row));
  return array;
}

}  // namespace

ContrastNodeParams ContrastNodeParams::loadFromROS(const ros::NodeHandle& nh) {
  ContrastNodeParams p;
  ftncfm_ros::loadTextParameters(
      nh, contrastOptionNames(),
      [&p](const std::string& name, const std::vector<std::string>& values) {
        setContrastOption(p.defaults, name, values);
      });
  if (p.defaults.lexicon_dir.empty()) p.defaults.lexicon_dir = installedLexiconDir();
  p.records_topic_timeout =
      ftncfm_ros::getPositiveParam(nh, "records_topic_timeout", p.records_topic_timeout);
  p.publish_images = ftncfm_ros::getParam(nh, "publish_images", p.publish_images);
  p.defaults.validateOptions();  // bad defaults fail at start-up, not at the first goal
  return p;
}

ContrastJobParams contrastJobParams(const ftncfm_msgs::RefineWeightsGoal& goal,
                                    const ContrastJobParams& defaults) {
  ContrastJobParams p = defaults;
  if (!goal.dataset_path.empty()) p.dataset_path = goal.dataset_path;
  if (!goal.model_path.empty()) p.model_path = goal.model_path;
  p.influence_path = goal.influence_path;  // "" = the topic
  if (goal.override_beta) p.refinement.beta = goal.beta;
  if (!goal.templates.empty()) p.templates = goal.templates;
  if (goal.counterexamples_per_elite > 0)
    p.counterexamples_per_elite = goal.counterexamples_per_elite;
  if (goal.override_seed) p.seed = goal.seed;
  if (!goal.output_path.empty()) p.output_path = goal.output_path;
  if (p.output_path.empty()) throw std::invalid_argument("no output_path (goal or parameter)");
  p.validate();
  return p;
}

ContrastNode::ContrastNode(ros::NodeHandle& private_nh, ContrastNodeParams params)
    : params_(std::move(params)),
      records_pub_(private_nh.advertise<ftncfm_msgs::InfluenceRecordArray>("records", 1, true)),
      original_pub_(private_nh.advertise<sensor_msgs::Image>("original", 1, true)),
      counterexample_pub_(private_nh.advertise<sensor_msgs::Image>("counterexample", 1, true)),
      stage_one_(private_nh, "influence_records"),
      server_(private_nh, "refine_weights",
              [this](const auto& goal, const auto& progress, const auto& cancel) {
                return run(goal, progress, cancel);
              }) {
  ros::NodeHandle render_nh(private_nh);
  render_nh.setCallbackQueue(&render_queue_);
  render_service_ =
      render_nh.advertiseService("render_counterexample", &ContrastNode::render, this);
  render_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &render_queue_);
  render_spinner_->start();
  server_.status().idle("waiting for a RefineWeights goal");
}

ContrastNode::~ContrastNode() {
  if (render_spinner_) render_spinner_->stop();
}

ftncfm_msgs::RefineWeightsResult ContrastNode::run(const ftncfm_msgs::RefineWeightsGoal& goal,
                                                   const ProgressSink& progress,
                                                   const CancelToken& cancel) {
  const ContrastJobParams params = contrastJobParams(goal, params_.defaults);
  std::unique_ptr<influence::InfluenceResults> from_topic;
  if (params.influence_path.empty()) {
    const auto records = stage_one_.wait(params_.records_topic_timeout, cancel);
    from_topic = std::make_unique<influence::InfluenceResults>(influence::resultsFromRos(*records));
    ROS_INFO_STREAM("contrast_node: " << records->records.size() << " stage-1 records from "
                                      << stage_one_.topic());
  }
  ROS_INFO_STREAM("contrast_node: refining the elites of "
                  << (from_topic ? stage_one_.topic() : params.influence_path) << " (beta "
                  << params.refinement.beta << ") -> " << params.output_path);
  ContrastJob job(params, from_topic.get());
  CounterexampleSink images;
  if (params_.publish_images) {
    images = [this](const CounterexampleView& view) {
      const ros::Time now = ros::Time::now();
      original_pub_.publish(ftncfm_ros::toRos(view.original, now, "camera"));
      counterexample_pub_.publish(ftncfm_ros::toRos(view.image, now, "camera"));
    };
  }
  const influence::InfluenceResults refined = job.run(progress, cancel, images);
  influence::writeInfluenceResults(refined, params.output_path);  // atomic
  job.removeJournal();
  records_pub_.publish(toRos(refined));
  const ContrastStats& stats = job.stats();
  ROS_INFO_STREAM("contrast_node: " << stats.elites << " elites: " << stats.scene << " scene, "
                                    << stats.language << " language counterexamples, "
                                    << stats.unrefined << " unrefined; original more helpful for "
                                    << refined.contrast.fraction_original_more_helpful << " -> "
                                    << params.output_path);
  if (stats.restored > 0) {
    ROS_INFO_STREAM("contrast_node: resumed: " << stats.restored << " of " << stats.elites
                                               << " elites from the journal of an earlier run");
  }
  ftncfm_msgs::RefineWeightsResult result;
  result.output_path = params.output_path;
  result.elites = stats.elites;
  result.scene_counterexamples = stats.scene;
  result.language_counterexamples = stats.language;
  result.unrefined_elites = stats.unrefined;
  result.fraction_original_more_helpful = refined.contrast.fraction_original_more_helpful;
  result.seconds = stats.seconds;
  return result;
}

bool ContrastNode::render(ftncfm_msgs::RenderCounterexample::Request& request,
                          ftncfm_msgs::RenderCounterexample::Response& response) {
  try {
    if (!render_job_) {
      ContrastJobParams p = params_.defaults;
      p.influence_path.clear();  // rendering needs no records
      if (p.dataset_path.empty() || p.model_path.empty()) {
        throw std::invalid_argument(
            "parameters dataset_path and model_path must name the data set "
            "and guide model to render from");
      }
      render_job_ = std::make_unique<ContrastJob>(p);
    }
    const CounterexampleView view =
        render_job_->render(ftncfm_ros::fromRos(request.id), request.template_name, request.seed);
    const ros::Time now = ros::Time::now();
    response.original = ftncfm_ros::toRos(view.original, now, "camera");
    response.image = ftncfm_ros::toRos(view.image, now, "camera");
    response.template_used = view.template_used;
    response.description = view.description;
    response.instruction = view.instruction;
    response.parse = view.parse_json;
    response.action_difference = view.action_difference;
    response.success = true;
  } catch (const std::exception& err) {
    response.success = false;
    response.error = err.what();
  }
  return true;
}

}  // namespace ftncfm::contrast
