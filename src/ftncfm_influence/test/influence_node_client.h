// What the node tests share: the tiny fixture files, the goal that matches the test configuration
// (test/influence_coordinator_test.yaml), its single-process reference, and an action client.
#pragma once

#include <ftncfm_msgs/ScoreInfluenceAction.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_influence/influence_job.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "influence_test_data.h"

namespace ftncfm::test {

using ScoreClient = ActionTestClient<ftncfm_msgs::ScoreInfluenceAction>;

// True once the client's goal has reported the scoring stage (s_val done) within timeout_s.
inline bool waitForScoringStage(ScoreClient& client, double timeout_s) {
  return client.waitForFeedback(
      [](const auto& feedback) {
        for (const auto& f : feedback) {
          if (f.progress.stage == "scoring") return true;
        }
        return false;
      },
      timeout_s);
}

// Lines in a text file (0 when it does not exist): a journal's key line plus one per shard.
inline size_t fileLineCount(const std::string& path) {
  std::ifstream in(path);
  size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

// The goal whose job equals tinyJobParams(files) under the test configuration.
inline ftncfm_msgs::ScoreInfluenceGoal tinyGoal(const test::ModelFixtureFiles& files,
                                                const std::string& output_path) {
  const influence::InfluenceJobParams p = tinyJobParams(files);
  ftncfm_msgs::ScoreInfluenceGoal goal;
  goal.dataset_path = files.dataset_path;
  goal.model_path = files.model_path;
  goal.depth = static_cast<uint32_t>(p.lissa.depth);
  goal.minibatch = static_cast<uint32_t>(p.lissa.minibatch_size);
  goal.seed = static_cast<uint32_t>(p.lissa.seed);
  goal.output_path = output_path;
  return goal;
}

inline std::vector<double> referenceScores(
    const test::ModelFixtureFiles& files,
    influence::ScoringMethod method = influence::InfluenceJobParams{}.scoring_method) {
  auto params = tinyJobParams(files);
  params.scoring_method = method;
  influence::InfluenceScoringJob job(params, {}, CancelToken());
  job.scoreAllLocally("reference", CancelToken());
  std::vector<double> scores;
  for (const auto& row : job.results(0).records) scores.push_back(row.base_score);
  return scores;
}

// The test configuration (test/influence_coordinator_test.yaml's job) as parameters of a
// coordinator the test starts itself; no_worker_timeout long, so only the fault under test ends
// a job.
inline void setTinyCoordinatorParams(const std::string& ns = "/influence_coordinator/") {
  ros::param::set(ns + "chunk_size", 4);
  ros::param::set(ns + "chunks_per_shard", 2);
  ros::param::set(ns + "heartbeat_timeout", 2.0);
  ros::param::set(ns + "no_worker_timeout", 120.0);
  ros::param::set(ns + "retry_after", 0.2);
  ros::param::set(ns + "lissa/power_iterations", 5);
  ros::param::set(ns + "lissa/power_batch_size", 16);
}

inline std::vector<double> scoresOf(const influence::InfluenceResults& results) {
  std::vector<double> scores;
  for (const auto& row : results.records) scores.push_back(row.base_score);
  return scores;
}

}  // namespace ftncfm::test
