// A checkpoint in closed loop over ROS (sim_node + policy_node, closed_loop.launch) against the
// library evaluator (ftncfm_evaluate's evaluate()) on the same checkpoint and evaluation seed:
// the per-step traces must be equal as text. The trace writes every number with max_digits10
// digits, so equal text means bitwise equal actions and states: both sides feed the network the
// same bytes (the rendered frame, resized by the model; the instruction; the float state) and
// run the same float operations with one torch thread, so nothing may differ, not even in the
// last bit (no tolerance: a tolerance would hide a frame or a state fed differently).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_models/torch_policy.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "ftncfm_sim/evaluation.h"
#include "ftncfm_sim/expert_policy.h"

namespace {

using namespace ftncfm;
using namespace ftncfm::sim;

constexpr const char* kTask = "push_red_cube_left_of_plate";
constexpr uint64_t kSeed = kEvaluationSeedBase + 3;
constexpr int kMaxSteps = 6;
constexpr int kFrameSize = 32;  // rendered frames; the tiny model's input is 16x16, so it resizes

RenderOptions frames() {
  RenderOptions options;
  options.width = options.height = kFrameSize;
  return options;
}

// A data set of one expert episode on a demonstration seed, in the simulator's state and action
// spaces, only to give the untrained checkpoint its vocabulary, normalization and metadata.
Dataset simDataset() {
  SimEnv env(makeScene(kTask, 7), frames());
  env.reset();
  ExpertPolicy expert(&env);
  expert.reset(env.spec().instruction);
  Dataset data;
  data.state_names = env.jointNames();
  data.action_names = {"vx", "vy", "vz", "gripper"};
  data.control_rate_hz = 1.0 / kControlPeriod;
  for (uint32_t step = 0; step < 12; ++step) {
    Sample s;
    s.id = SampleId{"sim", 0, step};
    s.task = kTask;
    s.obs = env.observe();
    s.action = expert.act(s.obs);
    env.step(s.action);
    data.train_indices.push_back(data.samples.size());
    data.samples.push_back(s);
  }
  return data;
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// roslaunch as a child process in its own process group (the test's ROS master, its environment).
class Launch {
 public:
  explicit Launch(std::vector<std::string> args) {
    args.insert(args.begin(), "roslaunch");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execvp("roslaunch", argv.data());
      ::_exit(127);
    }
  }
  ~Launch() { stop(); }
  // SIGINT to the group (roslaunch shuts its nodes down), SIGKILL if it is still there after 20 s.
  void stop() {
    if (pid_ <= 0) return;
    ::kill(-pid_, SIGINT);
    if (!ftncfm::test::waitUntil([this] { return reaped(); }, 20.0)) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }
  bool running() { return pid_ > 0 && !reaped(); }

 private:
  bool reaped() { return ::waitpid(pid_, nullptr, WNOHANG) == pid_; }
  pid_t pid_ = -1;
};

TEST(ClosedLoop, AnEpisodeOverRosEqualsTheLibraryEvaluatorStepForStep) {
  ftncfm::test::TempDir dir("closed_loop");
  const std::string checkpoint = dir.file("policy.ckpt");
  const Dataset data = simDataset();
  models::PolicyModel::forData(ftncfm::test::tinyModelConfig(), data, data.train_indices, 11)
      .save(checkpoint);
  const std::string label = "checkpoint:policy.ckpt";

  ros::NodeHandle nh;
  std::mutex mutex;
  std::string result_line;
  auto result_sub = nh.subscribe<std_msgs::String>(
      "/sim_node/result", 1, [&](const std_msgs::String::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        result_line = msg->data;
      });

  const std::string ros_trace = dir.file("ros_trace.csv");
  Launch launch({"ftncfm_sim", "closed_loop.launch", "checkpoint:=" + checkpoint,
                 std::string("task:=") + kTask, "seed:=" + std::to_string(kSeed),
                 "max_steps:=" + std::to_string(kMaxSteps),
                 "image_width:=" + std::to_string(kFrameSize),
                 "image_height:=" + std::to_string(kFrameSize), "policy_name:=" + label,
                 "trace_csv:=" + ros_trace, "exit_when_done:=false"});
  ASSERT_TRUE(ftncfm::test::waitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return !result_line.empty() || !launch.running();
      },
      180.0));
  std::string result;
  {
    std::lock_guard<std::mutex> lock(mutex);
    result = result_line;
  }
  ASSERT_FALSE(result.empty()) << "roslaunch ended without a result on /sim_node/result";
  launch.stop();
  const EpisodeResult over_ros = EpisodeResult::fromJsonLine(result);

  // The same checkpoint and seed in process, as ftncfm_evaluate runs it (one torch thread, as the
  // policy node's default).
  models::setTorchThreads(1);
  EvaluationOptions options;
  options.tasks = {kTask};
  options.episodes_per_task = 1;
  options.seed_base = kSeed;
  options.render = frames();
  options.max_steps = kMaxSteps;
  options.trace_csv = dir.file("eval_trace.csv");
  const auto model = std::make_shared<models::PolicyModel>(models::PolicyModel::load(checkpoint));
  const EvaluationReport report = evaluate(
      label,
      [&](const SimEnv&, uint64_t) -> std::unique_ptr<Policy> {
        return std::make_unique<models::TorchPolicy>(model->clone(), label);
      },
      options);

  const auto evaluated = lines(options.trace_csv);
  const auto over_topics = lines(ros_trace);
  ASSERT_GE(evaluated.size(), 2u);
  EXPECT_EQ(over_topics.size(), evaluated.size());
  for (size_t i = 0; i < std::min(evaluated.size(), over_topics.size()); ++i)
    EXPECT_EQ(over_topics[i], evaluated[i]) << "trace line " << i;
  EXPECT_EQ(over_ros.task, kTask);
  EXPECT_EQ(over_ros.seed, kSeed);
  EXPECT_EQ(over_ros.steps, static_cast<int>(report.tasks.at(kTask).mean_steps));
  EXPECT_EQ(over_ros.success, report.tasks.at(kTask).success_rate == 1.0);
  EXPECT_EQ(static_cast<int>(evaluated.size()) - 1, over_ros.steps);
  EXPECT_LE(over_ros.steps, kMaxSteps);

  // The untrained policy still acts on what it sees: its actions are not one constant vector.
  std::set<std::string> distinct;
  for (size_t i = 1; i < evaluated.size(); ++i) {
    std::vector<std::string> cells;
    std::stringstream row(evaluated[i]);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 18u);
    distinct.insert(cells[10] + "," + cells[11] + "," + cells[12] + "," + cells[13]);
  }
  EXPECT_GT(distinct.size(), 1u);
}

}  // namespace

int main(int argc, char** argv) {
  return ftncfm::test::runNodeTests(argc, argv, "test_closed_loop");
}
