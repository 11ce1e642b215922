// EpisodeRun (the stepper shared by the evaluator and sim_node) and StepTrace (exact numbers).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ftncfm_sim/episode_run.h"
#include "ftncfm_sim/evaluation.h"
#include "ftncfm_sim/step_trace.h"
#include "ftncfm_sim/task_registry.h"

namespace {

using namespace ftncfm;
using namespace ftncfm::sim;

RenderOptions noRendering() {
  RenderOptions o;
  o.backend = "none";
  return o;
}

const std::vector<float> kOddAction{1.0f / 3.0f, -0.1f, 0.7f, 0.123456789f};

TEST(EpisodeRun, StopsAtMaxStepsBelowTheTaskCapAndRefusesMoreSteps) {
  SimEnv env(makeScene("reach_red_cube", kEvaluationSeedBase), noRendering());
  EpisodeRun run(env, 3);
  EXPECT_EQ(run.cap(), 3);
  int steps = 0;
  while (!run.done()) {
    EXPECT_EQ(run.observe().state, env.state());
    run.apply({0, 0, 0, 0});
    ++steps;
  }
  EXPECT_EQ(steps, 3);
  EXPECT_EQ(run.steps(), 3);
  EXPECT_FALSE(run.success());
  EXPECT_THROW(run.apply({0, 0, 0, 0}), std::logic_error);
  EXPECT_EQ(EpisodeRun(env, 0).cap(), env.maxSteps());
  EXPECT_EQ(EpisodeRun(env, env.maxSteps() + 50).cap(), env.maxSteps());
  EXPECT_THROW(EpisodeRun(env, -1), std::invalid_argument);
}

TEST(EpisodeRun, RestartsTheEnvironment) {
  SimEnv env(makeScene("reach_red_cube", kEvaluationSeedBase), noRendering());
  const std::vector<float> start = env.state();
  env.step({0.2f, 0.2f, 0, 0});
  ASSERT_NE(env.state(), start);
  EpisodeRun run(env);
  EXPECT_EQ(env.state(), start);
}

class ConstantPolicy : public Policy {
 public:
  std::vector<float> act(const Observation&) override { return kOddAction; }
  std::string name() const override { return "constant"; }
};

TEST(StepTrace, RowsReadBackToTheSameBits) {
  const std::string path = testing::TempDir() + "/exact_trace.csv";
  SimEnv env(makeScene("reach_red_cube", kEvaluationSeedBase), noRendering());
  std::vector<std::vector<double>> positions;
  {
    StepTrace trace(path);
    ConstantPolicy policy;
    trace.beginEpisode(env, "constant");
    const EpisodeResult r = runEpisode(
        env, policy,
        [&](int step, const Observation& obs, const std::vector<float>& action) {
          const auto ee = env.endEffectorPose().pos;
          positions.push_back({ee[0], ee[1], ee[2]});
          trace.record(step, obs, action);
        },
        4);
    trace.endEpisode();
    EXPECT_EQ(r.steps, 4);
    EXPECT_THROW(trace.record(0, Observation(), kOddAction), std::logic_error);
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("policy,task,seed,step,ee_x", 0), 0u);
  size_t rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 18u);
    EXPECT_EQ(cells[3], std::to_string(rows));
    for (int k = 0; k < 3; ++k) {
      const double read = std::strtod(cells[4 + k].c_str(), nullptr);
      EXPECT_EQ(std::memcmp(&read, &positions[rows][k], sizeof read), 0) << cells[4 + k];
    }
    for (int k = 0; k < 4; ++k) {
      const float read = std::strtof(cells[10 + k].c_str(), nullptr);
      EXPECT_EQ(std::memcmp(&read, &kOddAction[k], sizeof read), 0) << cells[10 + k];
    }
    ++rows;
  }
  EXPECT_EQ(rows, 4u);
  EXPECT_THROW(StepTrace(testing::TempDir() + "/no/such/dir/t.csv"), std::runtime_error);
}

}  // namespace
