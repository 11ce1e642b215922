// Tasks: the registry, seeded layouts, experts that succeed, predicates that reject failures,
// and resumable evaluation.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "ftncfm_sim/evaluation.h"
#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/random_policy.h"
#include "ftncfm_sim/scene_edit.h"
#include "ftncfm_sim/success.h"
#include "ftncfm_sim/task_registry.h"

using namespace ftncfm;
using namespace ftncfm::sim;

namespace {

RenderOptions noRendering() {
  RenderOptions o;
  o.backend = "none";  // the predicates and experts use privileged state only
  return o;
}

class ZeroPolicy : public Policy {
 public:
  std::vector<float> act(const Observation&) override { return {0, 0, 0, 0}; }
  std::string name() const override { return "zero"; }
};

}  // namespace

TEST(Tasks, RegistryHasEnoughTasksAndFamilies) {
  std::set<std::string> families, names;
  for (const auto& t : taskRegistry()) {
    families.insert(t.family);
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_GE(t.phrasings.size(), 3u) << t.name;
    EXPECT_GE(t.max_steps, 50);
    EXPECT_LE(t.max_steps, 100);
  }
  EXPECT_GE(names.size(), 8u);
  EXPECT_GE(families.size(), 3u);
  EXPECT_THROW(findTask("juggle"), std::invalid_argument);
}

TEST(Tasks, ScenesAreSeededAndVaried) {
  for (const auto& t : taskRegistry()) {
    std::set<std::string> phrasings, hashes;
    for (uint64_t seed = 0; seed < 12; ++seed) {
      const SceneSpec s = makeScene(t.name, seed);
      EXPECT_EQ(s.toJson(), makeScene(t.name, seed).toJson());
      EXPECT_GE(s.objects.size(), 4u);  // distractors: the policy must look
      EXPECT_TRUE(s.hasObject(t.key_object));
      phrasings.insert(s.instruction);
      hashes.insert(s.hash());
    }
    EXPECT_GE(phrasings.size(), 2u) << t.name;
    EXPECT_EQ(hashes.size(), 12u) << t.name;
  }
}

TEST(Tasks, ExpertSucceedsOnFixedSeedsOfEveryTask) {
  std::unique_ptr<SimEnv> env;
  for (const auto& t : taskRegistry()) {
    for (uint64_t seed : {7ull, 123ull, 4567ull}) {
      const SceneSpec spec = makeScene(t.name, seed);
      if (env)
        env->rebuild(spec, false);
      else
        env = std::make_unique<SimEnv>(spec, noRendering());
      EXPECT_FALSE(env->success()) << t.name << " " << seed << " starts solved";
      ExpertPolicy expert(env.get());
      const EpisodeResult r = runEpisode(*env, expert);
      EXPECT_TRUE(r.success) << t.name << " seed " << seed << " phase " << expert.phase();
      EXPECT_LE(r.steps, t.max_steps);
    }
  }
}

TEST(Tasks, NoOpAndRandomEpisodesFail) {
  std::unique_ptr<SimEnv> env;
  int random_successes = 0, random_episodes = 0;
  for (const auto& t : taskRegistry()) {
    const SceneSpec spec = makeScene(t.name, 99);
    if (env)
      env->rebuild(spec, false);
    else
      env = std::make_unique<SimEnv>(spec, noRendering());
    ZeroPolicy zero;
    const EpisodeResult r = runEpisode(*env, zero);
    EXPECT_FALSE(r.success) << t.name;
    EXPECT_EQ(r.steps, t.max_steps);
    RandomPolicy random(5);
    random_successes += runEpisode(*env, random).success ? 1 : 0;
    ++random_episodes;
  }
  EXPECT_LE(random_successes, 1) << "of " << random_episodes;
}

TEST(Tasks, PredicatesFollowTheRelation) {
  // Pick-place: the ball put into the bowl succeeds; held there by closed fingers it does not.
  {
    SceneSpec spec = makeScene("pick_ball_into_bowl", 3);
    SimEnv env(spec, noRendering());
    const Pose bowl = env.objectPose("white_bowl");
    auto poses = env.objectPoses();
    poses["yellow_ball"].pos = {{bowl.pos[0], bowl.pos[1], 0.04}};
    env.setState({0.2, 0.15, 0.2, 0, 0}, poses);
    EXPECT_TRUE(env.success());
    poses["yellow_ball"].pos = {{bowl.pos[0] + 0.15, bowl.pos[1], 0.032}};
    env.setState({0.2, 0.15, 0.2, 0, 0}, poses);
    EXPECT_FALSE(env.success());
  }
  // Push: left of the plate succeeds; moving the cube to its right (a counterexample) fails.
  {
    SceneSpec spec = makeScene("push_red_cube_left_of_plate", 8);
    const ObjectSpec& plate = spec.object("blue_plate");
    const ObjectSpec& cube = spec.object("red_cube");
    Pose left{{{plate.pos[0] - 0.13, plate.pos[1] + 0.01, cube.restHeight()}}, {{1, 0, 0, 0}}};
    Pose right{{{plate.pos[0] + 0.13, plate.pos[1], cube.restHeight()}}, {{1, 0, 0, 0}}};
    Pose plate_pose{plate.pos, plate.quat};
    EXPECT_TRUE(relationHolds("left_of", cube, left, plate, plate_pose));
    EXPECT_FALSE(relationHolds("left_of", cube, right, plate, plate_pose));
    EXPECT_TRUE(relationHolds("right_of", cube, right, plate, plate_pose));
    Pose lifted = left;
    lifted.pos[2] += 0.1;
    EXPECT_FALSE(relationHolds("left_of", cube, lifted, plate, plate_pose));
  }
  EXPECT_THROW(relationHolds("under", ObjectSpec(), Pose(), ObjectSpec(), Pose()),
               std::invalid_argument);
}

TEST(Tasks, ActionsAreValidated) {
  SimEnv env(makeScene("reach_red_cube", 0), noRendering());
  EXPECT_THROW(env.step({0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(env.step({0, NAN, 0, 0}), std::invalid_argument);
  // Velocities are clipped: one step moves at most kMaxSpeed * kControlPeriod (plus servo lag).
  const double x0 = env.endEffectorPose().pos[0];
  for (int i = 0; i < 5; ++i) env.step({10.0f, 0, 0, -1});
  EXPECT_LT(env.endEffectorPose().pos[0] - x0, 5 * kMaxSpeed * kControlPeriod + 1e-3);
  EXPECT_GT(env.endEffectorPose().pos[0] - x0, 0.05);
  EXPECT_EQ(env.stepCount(), 5);
  EXPECT_NEAR(env.simTime(), 0.5, 1e-9);
}

// The header and the comma-separated cells of every row of a CSV file.
std::pair<std::string, std::vector<std::vector<std::string>>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::stringstream stream(line);
    rows.emplace_back();
    for (std::string cell; std::getline(stream, cell, ',');) rows.back().push_back(cell);
  }
  return {header, rows};
}

TEST(Evaluation, TraceRecordsEveryStepWithTheExpertsActionOnTheSameState) {
  const std::string path = testing::TempDir() + "/eval_trace.csv";
  std::remove(path.c_str());
  EvaluationOptions options;
  options.tasks = {"pick_ball_into_bowl"};
  options.episodes_per_task = 1;
  options.render = noRendering();
  options.trace_csv = path;
  const PolicyFactory expert = [](const SimEnv& env, uint64_t) {
    return std::make_unique<ExpertPolicy>(&env);
  };
  const EvaluationReport report = evaluate("expert", expert, options);
  const auto [header, rows] = readCsv(path);
  EXPECT_EQ(header.rfind("policy,task,seed,step,ee_x", 0), 0u);
  ASSERT_EQ(rows.size(), static_cast<size_t>(report.tasks.at("pick_ball_into_bowl").mean_steps));
  for (size_t t = 0; t < rows.size(); ++t) {
    ASSERT_EQ(rows[t].size(), 18u);
    EXPECT_EQ(rows[t][3], std::to_string(t));
    // The traced policy is the expert itself: its action and the shadow expert's agree.
    for (int i = 0; i < 4; ++i) EXPECT_EQ(rows[t][10 + i], rows[t][14 + i]) << "step " << t;
  }
  // A random policy's trace shows the expert disagreeing with it.
  const PolicyFactory random = [](const SimEnv&, uint64_t seed) {
    return std::make_unique<RandomPolicy>(seed);
  };
  evaluate("random", random, options);
  int disagreements = 0;
  for (const auto& row : readCsv(path).second) {
    ASSERT_EQ(row.size(), 18u);
    disagreements += row[10] != row[14] ? 1 : 0;
  }
  EXPECT_GT(disagreements, 10);
  options.trace_csv = testing::TempDir() + "/no/such/dir/trace.csv";
  EXPECT_THROW(evaluate("expert", expert, options), std::runtime_error);
}

TEST(Evaluation, ResumesFromTheResultsFile) {
  const std::string path = testing::TempDir() + "/eval_resume.jsonl";
  std::remove(path.c_str());
  EvaluationOptions options;
  options.tasks = {"reach_red_cube"};
  options.episodes_per_task = 2;
  options.results_jsonl = path;
  options.render = noRendering();
  int made = 0;
  const PolicyFactory factory = [&](const SimEnv& env, uint64_t) {
    ++made;
    return std::make_unique<ExpertPolicy>(&env);
  };
  EvaluationReport first = evaluate("expert", factory, options);
  EXPECT_EQ(made, 2);
  options.episodes_per_task = 3;
  EvaluationReport second = evaluate("expert", factory, options);
  EXPECT_EQ(made, 3);  // only the new episode ran
  EXPECT_EQ(second.tasks["reach_red_cube"].episodes, 3);
  EXPECT_DOUBLE_EQ(second.tasks["reach_red_cube"].success_rate, 1.0);
  std::ifstream in(path);
  int lines = 0;
  for (std::string l; std::getline(in, l);) {
    const EpisodeResult r = EpisodeResult::fromJsonLine(l);
    EXPECT_GE(r.seed, kEvaluationSeedBase);
    ++lines;
  }
  EXPECT_EQ(lines, 3);
  EXPECT_NE(second.table().find("reach_red_cube"), std::string::npos);
}

// A retrained policy under the same name must not inherit the old episodes.
TEST(Evaluation, ResumeRefusesEpisodesOfAnotherPolicyId) {
  const std::string path = testing::TempDir() + "/eval_policy_id.jsonl";
  std::remove(path.c_str());
  EvaluationOptions options;
  options.tasks = {"reach_red_cube"};
  options.episodes_per_task = 1;
  options.results_jsonl = path;
  options.render = noRendering();
  options.policy_id = "aaaa";
  const PolicyFactory factory = [](const SimEnv& env, uint64_t) {
    return std::make_unique<ExpertPolicy>(&env);
  };
  evaluate("seed1", factory, options);
  {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(EpisodeResult::fromJsonLine(line).policy_id, "aaaa");
  }
  options.episodes_per_task = 2;
  EXPECT_NO_THROW(evaluate("seed1", factory, options));  // same id: resumes
  options.policy_id = "bbbb";
  try {
    evaluate("seed1", factory, options);
    FAIL() << "episodes of another checkpoint were inherited";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("made by policy aaaa, this run's is bbbb"),
              std::string::npos)
        << error.what();
  }
  EXPECT_NO_THROW(evaluate("seed1_retrained", factory, options));  // another name is fine
}
