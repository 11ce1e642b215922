// The expert oracle and the validation on the simulator: the expert reproduces the recorded
// action on the unmodified state at mid-episode steps, accepts the templates' counterexamples and
// rejects an unmodified copy, an irrelevant edit, interpenetration, an object out of view and a
// scene that does not load; the generator's errors name what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "expert_state_fixture.h"
#include "ftncfm_contrast/counterexample_generator.h"
#include "ftncfm_contrast/counterexample_validation.h"
#include "ftncfm_contrast/expert_oracle.h"
#include "ftncfm_sim/object_catalog.h"
#include "ftncfm_sim/scene_edit.h"

namespace ftncfm {
namespace contrast {
namespace {

using testing::contextOf;
using testing::ExpertState;
using testing::expertStateAt;
using testing::familyTasks;
using testing::noRendering;
using testing::parseOf;

// Steps spread over each family's episode (pick_place: approach, descend, close, lift, carry...).
const std::map<std::string, std::vector<int>> kSteps = {
    {"reach_red_cube", {3, 8, 14}},
    {"push_red_cube_left_of_plate", {5, 15, 25, 35}},
    {"pick_ball_into_bowl", {5, 12, 18, 24, 32, 40}}};

ValidationResult validate(const ExpertState& s, const sim::SceneSpec& edited,
                          const ValidationParams& params = {}) {
  const InstructionParse p = parseOf(s.scene.instruction);
  const TemplateParams tp;
  sim::SimEnv env(s.scene, noRendering());
  return validateCounterexample(env, edited, s.joints, s.action, contextOf(p, s, tp), params);
}

TEST(ExpertOracle, ReproducesTheRecordedActionAtMidEpisodeSteps) {
  const ValidationParams params;
  for (const auto& task : familyTasks()) {
    std::set<std::string> phases;
    for (int step : kSteps.at(task)) {
      const ExpertState s = expertStateAt(task, 3, step);
      sim::SimEnv env(s.scene, noRendering());
      placeScene(env, s.scene, s.joints, s.action[3], params.settle_steps);
      const PhaseInference inf = inferExpertPhases(env, s.action, params.reproduce_tolerance,
                                                   params.gripper_reproduce_tolerance);
      EXPECT_FALSE(inf.consistent.empty())
          << task << " step " << step << " (phase " << s.phase << "): closest "
          << toString(inf.closest) << " differs by " << inf.difference.velocity;
      EXPECT_LE(inf.difference.velocity, params.reproduce_tolerance) << task << " step " << step;
      bool true_phase = false;
      for (const auto& c : inf.consistent) true_phase = true_phase || c.phase == s.phase;
      EXPECT_TRUE(true_phase) << task << " step " << step << ": " << s.phase
                              << " is not among the consistent phases";
      phases.insert(s.phase);
    }
    EXPECT_GE(phases.size(), 2u) << task << ": the steps should cover several phases";
  }
}

TEST(ExpertOracle, ResumingAtAnUnknownPhaseNamesTheFamilysPhases) {
  sim::SimEnv env(sim::makeScene("push_red_cube_left_of_plate", 0), noRendering());
  sim::ExpertPolicy expert(&env);
  try {
    expert.resumeAt("carry");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'carry' (phases: start, rise, approach, descend, push, "
                                         "retreat)"),
              std::string::npos)
        << e.what();
  }
  expert.resumeAt("push", 2);
  EXPECT_EQ(expert.phase(), "push");
  EXPECT_THROW(sim::ExpertPolicy::phases("stack"), std::invalid_argument);
}

TEST(ExpertOracle, ActionDifferenceSeparatesVelocityAndGripper) {
  const ActionDifference d = actionDifference({0.1f, 0, 0, 1}, {0.1f, 0.03f, 0.04f, -1});
  EXPECT_NEAR(d.velocity, 0.05, 1e-6);
  EXPECT_NEAR(d.gripper, 2.0, 1e-6);
  EXPECT_THROW(actionDifference({0, 0, 0}, {0, 0, 0, 0}), std::invalid_argument);
}

TEST(CounterexampleValidation, RejectsAnUnmodifiedCopyAndAnIrrelevantEdit) {
  for (const auto& task : familyTasks()) {
    for (int step : kSteps.at(task)) {
      const ExpertState s = expertStateAt(task, 3, step);
      const ValidationResult same = validate(s, s.scene);
      EXPECT_FALSE(same.valid) << task << " step " << step << ": " << same.reason;
      EXPECT_NE(same.reason.find("still acts as recorded"), std::string::npos) << same.reason;
      EXPECT_LE(same.action_difference, 0.05);
      // A distractor recolored: the instruction and the expert do not care.
      std::string distractor;
      for (const auto& o : s.scene.objects)
        if (o.name != s.scene.key_object && o.name != s.scene.reference_object) distractor = o.name;
      const std::string color = s.scene.object(distractor).color == "cyan" ? "black" : "cyan";
      const ValidationResult irrelevant =
          validate(s, sim::recolorObject(s.scene, distractor, color));
      EXPECT_FALSE(irrelevant.valid) << task << " step " << step << ": " << irrelevant.reason;
    }
  }
}

// Whether some of the steps of kSteps has a valid counterexample of the template. Scale never
// contradicts the pick-and-place expert in one action: its approach and carry ignore the key's
// size, its grasp height is clamped at 1 cm, the closed fingers still hold a shrunk key, and an
// enlarged key near the gripper interpenetrates the fingers (docs/counterexamples.md).
bool expectedValid(const std::string& task, const std::string& name) {
  return !(task == "pick_ball_into_bowl" && name == "scale");
}

TEST(CounterexampleValidation, AcceptsEveryTemplateInEveryFamily) {
  // Each accepted counterexample really is one on the simulator; the refused ones were refused by
  // the simulator (the oracle or the contact check), not by assumption.
  const Lexicon& lexicon = testing::defaultParser().lexicon();
  for (const auto& task : familyTasks()) {
    for (const auto& name : templateNames()) {
      int accepted = 0;
      std::string reasons;
      for (int step : kSteps.at(task)) {
        const ExpertState s = expertStateAt(task, 3, step);
        const InstructionParse p = parseOf(s.scene.instruction);
        sim::SimEnv env(s.scene, noRendering());
        const auto r = generateCounterexamples(env, s.scene, s.joints, s.action, p, lexicon, {name},
                                               GeneratorParams(), 11);
        if (!r.ok()) {
          reasons += "\n  step " + std::to_string(step) + ": " + r.error();
          const bool simulator = r.error().find("still acts as recorded") != std::string::npos ||
                                 r.error().find("interpenetration") != std::string::npos;
          EXPECT_TRUE(simulator || expectedValid(task, name)) << r.error();
          continue;
        }
        ASSERT_EQ(r.value().size(), 1u);
        const Counterexample& c = r.value().front();
        EXPECT_EQ(c.template_name, name);
        EXPECT_TRUE(c.validation.valid);
        EXPECT_NE(c.spec.hash(), s.scene.hash());
        // The environment holds the edited scene (V' renders from it).
        EXPECT_EQ(env.spec().hash(), c.spec.hash());
        ++accepted;
      }
      if (expectedValid(task, name))
        EXPECT_GT(accepted, 0) << task << " / " << name << ":" << reasons;
      else
        EXPECT_EQ(accepted, 0) << task << " / " << name << ": update docs/counterexamples.md";
    }
  }
}

TEST(CounterexampleValidation, ExpertDecidesScaleAndPosition) {
  // Neither changes what the phrase names, so only the expert's action can make them valid.
  const ExpertState s = expertStateAt("reach_red_cube", 3, 3);
  const InstructionParse p = parseOf(s.scene.instruction);
  const TemplateParams tp;
  const TemplateContext ctx = contextOf(p, s, tp);
  for (const std::string name : {"scale", "position"}) {
    const TemplateEdit e = makeTemplate(name)->apply(ctx);
    const ValidationResult v = validate(s, e.spec);
    EXPECT_TRUE(v.valid) << name << ": " << v.reason;
    EXPECT_GT(v.action_difference, 0.05) << name;
    EXPECT_NE(v.reason.find("expert acts differently"), std::string::npos) << v.reason;
    // With a threshold above any possible difference the same edit is refused.
    ValidationParams strict;
    strict.action_threshold = 1.0;
    strict.gripper_threshold = 3.0;
    EXPECT_FALSE(validate(s, e.spec, strict).valid) << name;
  }
}

TEST(CounterexampleValidation, RejectsInterpenetrationOutOfViewAndUnloadable) {
  const ExpertState s = expertStateAt("push_red_cube_left_of_plate", 3, 5);
  // The key pushed into a distractor.
  std::string solid;
  for (const auto& o : s.scene.objects)
    if (o.graspable() && o.name != s.scene.key_object) solid = o.name;
  ASSERT_FALSE(solid.empty());
  const auto& d = s.scene.object(solid);
  const ValidationResult overlap =
      validate(s, sim::moveObject(s.scene, s.scene.key_object, d.pos[0] + 0.01, d.pos[1]));
  EXPECT_FALSE(overlap.valid);
  EXPECT_NE(overlap.reason.find("interpenetration"), std::string::npos) << overlap.reason;
  EXPECT_NE(overlap.reason.find(solid), std::string::npos) << overlap.reason;
  // Off the front edge of the table, below the camera's view.
  const ValidationResult hidden =
      validate(s, sim::moveObject(s.scene, s.scene.key_object, 0.0, -0.45));
  EXPECT_FALSE(hidden.valid);
  EXPECT_NE(hidden.reason.find("not in the camera's view"), std::string::npos) << hidden.reason;
  // A spec the MJCF builder refuses.
  sim::SceneSpec broken = s.scene;
  broken.objects.front().size = {-0.01};
  const ValidationResult unloadable = validate(s, broken);
  EXPECT_FALSE(unloadable.valid);
  EXPECT_NE(unloadable.reason.find("does not load"), std::string::npos) << unloadable.reason;
}

TEST(CounterexampleGenerator, FollowsTheOrderAndReturnsUpToCount) {
  const ExpertState s = expertStateAt("reach_red_cube", 3, 3);
  const InstructionParse p = parseOf(s.scene.instruction);
  sim::SimEnv env(s.scene, noRendering());
  GeneratorParams params;
  params.count = 5;
  const auto r = generateCounterexamples(env, s.scene, s.joints, s.action, p,
                                         testing::defaultParser().lexicon(), {}, params, 11);
  ASSERT_TRUE(r.ok()) << r.error();
  const auto order = templateOrder(p);
  ASSERT_GE(r.value().size(), 3u);
  size_t next = 0;
  for (const auto& c : r.value()) {
    while (next < order.size() && order[next] != c.template_name) ++next;
    EXPECT_LT(next, order.size()) << c.template_name << " out of order";
  }
  params.count = 1;
  const auto one = generateCounterexamples(env, s.scene, s.joints, s.action, p,
                                           testing::defaultParser().lexicon(), {}, params, 11);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one.value().size(), 1u);
  EXPECT_EQ(one.value().front().template_name, r.value().front().template_name);
}

TEST(CounterexampleGenerator, InvalidRequestsGetClearErrors) {
  const ExpertState s = expertStateAt("reach_red_cube", 3, 3);
  const Lexicon& lexicon = testing::defaultParser().lexicon();
  sim::SimEnv env(s.scene, noRendering());
  const GeneratorParams params;
  // An object the scene does not have.
  const auto unknown = generateCounterexamples(
      env, s.scene, s.joints, s.action, parseOf("touch the blue ball"), lexicon, {}, params, 1);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().find("key object: no scene object is a blue ball"), std::string::npos)
      << unknown.error();
  // No applicable template: color for an instruction without a color word.
  const ExpertState ball = expertStateAt("reach_yellow_ball", 3, 3);
  sim::SimEnv ball_env(ball.scene, noRendering());
  const auto none =
      generateCounterexamples(ball_env, ball.scene, ball.joints, ball.action,
                              parseOf("touch the ball"), lexicon, {"color"}, params, 1);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().find("color: not applicable: the instruction names no color"),
            std::string::npos)
      << none.error();
  // No valid placement: every place is too close.
  GeneratorParams far = params;
  far.templates.min_displacement = 2.0;
  const auto nowhere =
      generateCounterexamples(env, s.scene, s.joints, s.action, parseOf(s.scene.instruction),
                              lexicon, {"position", "twin"}, far, 1);
  ASSERT_FALSE(nowhere.ok());
  EXPECT_NE(nowhere.error().find("position: no reachable"), std::string::npos) << nowhere.error();
  EXPECT_NE(nowhere.error().find("twin: no reachable"), std::string::npos) << nowhere.error();
  EXPECT_THROW(generateCounterexamples(env, s.scene, s.joints, s.action,
                                       parseOf(s.scene.instruction), lexicon, {"mass"}, params, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace contrast
}  // namespace ftncfm
