// Each template changes what it says and nothing else (every other object's pose, size and color
// equal), on mid-episode expert states of every family; the order follows the parse; requests a
// template cannot serve get clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "expert_state_fixture.h"
#include "ftncfm_contrast/counterexample_template.h"
#include "ftncfm_sim/mjcf_builder.h"
#include "ftncfm_sim/object_catalog.h"
#include "ftncfm_sim/success.h"

namespace ftncfm {
namespace contrast {
namespace {

using testing::contextOf;
using testing::ExpertState;
using testing::expertStateAt;
using testing::familyTasks;
using testing::parseOf;

const std::vector<int> kSteps = {0, 12, 25};

bool sameObject(const sim::ObjectSpec& a, const sim::ObjectSpec& b) {
  return a.name == b.name && a.shape == b.shape && a.size == b.size && a.color == b.color &&
         a.rgba == b.rgba && a.pos == b.pos && a.quat == b.quat;
}

// Every object of `original` except `changed` is in `edited`, identical; the instruction and task
// fields are kept.
void expectOthersUnchanged(const sim::SceneSpec& original, const sim::SceneSpec& edited,
                           const std::string& changed) {
  EXPECT_EQ(edited.task, original.task);
  EXPECT_EQ(edited.instruction, original.instruction);
  EXPECT_EQ(edited.relation, original.relation);
  EXPECT_EQ(edited.reference_object, original.reference_object);
  for (const auto& o : original.objects) {
    if (o.name == changed) continue;
    ASSERT_TRUE(edited.hasObject(o.name)) << o.name << " is gone";
    EXPECT_TRUE(sameObject(o, edited.object(o.name))) << o.name << " changed";
  }
}

struct Case {
  ExpertState state;
  InstructionParse parse;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& task : familyTasks())
    for (int step : kSteps) {
      ExpertState s = expertStateAt(task, 3, step);
      InstructionParse p = parseOf(s.scene.instruction);
      out.push_back({s, p});
    }
  return out;
}

std::string where(const Case& c) {
  return c.state.scene.task + " step " + std::to_string(c.state.step) + " ('" +
         c.state.scene.instruction + "')";
}

TEST(CounterexampleTemplates, SubstitutionPutsAnotherShapeInTheKeysPlace) {
  const TemplateParams params;
  for (const Case& c : cases()) {
    const TemplateContext ctx = contextOf(c.parse, c.state, params);
    const auto t = makeTemplate("substitution");
    ASSERT_EQ(t->applicable(ctx), "") << where(c);
    const TemplateEdit e = t->apply(ctx);
    const sim::ObjectSpec& key = c.state.scene.object(ctx.key_object);
    ASSERT_FALSE(e.spec.hasObject(key.name)) << where(c);
    ASSERT_EQ(e.spec.objects.size(), c.state.scene.objects.size());
    const sim::ObjectSpec& sub = e.spec.object(e.spec.key_object);
    EXPECT_NE(sub.shape, key.shape);
    EXPECT_EQ(sub.color, key.color);
    EXPECT_EQ(sub.pos[0], key.pos[0]);
    EXPECT_EQ(sub.pos[1], key.pos[1]);
    EXPECT_NEAR(sub.pos[2] - sub.restHeight(), key.pos[2] - key.restHeight(), 1e-12);
    EXPECT_EQ(sub.quat, key.quat);
    EXPECT_EQ(sub.size, sim::defaultSize(sub.shape));
    EXPECT_NE(e.description.find(key.name), std::string::npos) << e.description;
    expectOthersUnchanged(c.state.scene, e.spec, key.name);
  }
}

TEST(CounterexampleTemplates, ScaleMultipliesEverySizeByALargeFactor) {
  TemplateParams params;
  std::set<double> factors_seen;
  for (const Case& c : cases()) {
    for (int variant : {0, 1}) {
      TemplateContext ctx = contextOf(c.parse, c.state, params);
      ctx.variant = variant;  // the first choice, then the other factor
      const TemplateEdit e = makeTemplate("scale")->apply(ctx);
      const sim::ObjectSpec& key = c.state.scene.object(ctx.key_object);
      const sim::ObjectSpec& scaled = e.spec.object(key.name);
      const double factor = scaled.size[0] / key.size[0];
      EXPECT_TRUE(std::abs(factor - params.scale_up) < 1e-9 ||
                  std::abs(factor - params.scale_down) < 1e-9)
          << where(c) << ": factor " << factor;
      factors_seen.insert(std::round(factor * 100) / 100);
      for (size_t i = 0; i < key.size.size(); ++i)
        EXPECT_NEAR(scaled.size[i], key.size[i] * factor, 1e-12);
      EXPECT_EQ(scaled.shape, key.shape);
      EXPECT_EQ(scaled.color, key.color);
      EXPECT_EQ(scaled.pos[0], key.pos[0]);
      EXPECT_EQ(scaled.pos[1], key.pos[1]);
      // It stays on its support.
      EXPECT_NEAR(scaled.pos[2] - scaled.restHeight(), key.pos[2] - key.restHeight(), 1e-12);
      expectOthersUnchanged(c.state.scene, e.spec, key.name);
    }
  }
  EXPECT_EQ(factors_seen, (std::set<double>{params.scale_down, params.scale_up}));
  // The factor is a parameter.
  params.scale_down = 0.5;
  params.scale_up = 3.0;
  const Case c = cases().front();
  const TemplateEdit e = makeTemplate("scale")->apply(contextOf(c.parse, c.state, params));
  const double f = e.spec.object("red_cube").size[0] / c.state.scene.object("red_cube").size[0];
  EXPECT_TRUE(std::abs(f - 0.5) < 1e-9 || std::abs(f - 3.0) < 1e-9) << f;
}

TEST(CounterexampleTemplates, ScaleGoesDownWhenTheEnlargedObjectWouldHitTheGripper) {
  // The grasped ball in pick_ball_into_bowl: the gripper is around it.
  ExpertState s = expertStateAt("pick_ball_into_bowl", 3, 0);
  for (int step = 1; step < 100 && s.phase != "carry"; ++step)
    s = expertStateAt("pick_ball_into_bowl", 3, step);
  ASSERT_EQ(s.phase, "carry");
  const InstructionParse p = parseOf(s.scene.instruction);
  const TemplateParams params;
  const TemplateEdit e = makeTemplate("scale")->apply(contextOf(p, s, params));
  EXPECT_NEAR(e.spec.object("yellow_ball").size[0], 0.4 * s.scene.object("yellow_ball").size[0],
              1e-12);
  EXPECT_NE(e.description.find("gripper"), std::string::npos) << e.description;
}

TEST(CounterexampleTemplates, PositionMovesTheKeyWhereTheRelationIsFalse) {
  const TemplateParams params;
  for (const Case& c : cases()) {
    for (uint64_t seed : {1u, 2u}) {
      const TemplateContext ctx = contextOf(c.parse, c.state, params, seed);
      const TemplateEdit e = makeTemplate("position")->apply(ctx);
      const sim::ObjectSpec& key = c.state.scene.object(ctx.key_object);
      const sim::ObjectSpec& moved = e.spec.object(key.name);
      EXPECT_GE(std::hypot(moved.pos[0] - key.pos[0], moved.pos[1] - key.pos[1]),
                params.min_displacement)
          << where(c);
      EXPECT_NEAR(moved.pos[2], key.restHeight(), 1e-12);  // on the table
      EXPECT_EQ(moved.size, key.size);
      EXPECT_EQ(moved.shape, key.shape);
      EXPECT_EQ(moved.color, key.color);
      EXPECT_LE(std::abs(moved.pos[0]) + moved.footprintRadius(), sim::Workspace::kObjectHalfX);
      EXPECT_LE(std::abs(moved.pos[1]) + moved.footprintRadius(), sim::Workspace::kObjectHalfY);
      for (const auto& o : e.spec.objects) {
        if (o.name == key.name) continue;
        EXPECT_GT(std::hypot(o.pos[0] - moved.pos[0], o.pos[1] - moved.pos[1]),
                  o.footprintRadius() + moved.footprintRadius())
            << where(c) << ": on " << o.name;
      }
      if (!ctx.reference_object.empty()) {
        const sim::ObjectSpec& ref = e.spec.object(ctx.reference_object);
        EXPECT_FALSE(sim::relationHolds(c.parse.relation, moved, {moved.pos, moved.quat}, ref,
                                        {ref.pos, ref.quat}))
            << where(c);
      }
      expectOthersUnchanged(c.state.scene, e.spec, key.name);
    }
  }
}

TEST(CounterexampleTemplates, ColorRecolorsTheKeyAwayFromTheNamedColor) {
  const TemplateParams params;
  std::set<std::string> colors;
  for (const Case& c : cases()) {
    for (uint64_t seed : {1u, 2u, 3u}) {
      const TemplateContext ctx = contextOf(c.parse, c.state, params, seed);
      const TemplateEdit e = makeTemplate("color")->apply(ctx);
      const sim::ObjectSpec& key = c.state.scene.object(ctx.key_object);
      const sim::ObjectSpec& recolored = e.spec.object(key.name);  // same identity
      EXPECT_NE(recolored.color, key.color);
      EXPECT_NE(recolored.color, c.parse.key.color);
      EXPECT_EQ(recolored.rgba, sim::colorRgba(recolored.color));
      EXPECT_EQ(recolored.pos, key.pos);
      EXPECT_EQ(recolored.quat, key.quat);
      EXPECT_EQ(recolored.size, key.size);
      colors.insert(recolored.color);
      expectOthersUnchanged(c.state.scene, e.spec, key.name);
    }
  }
  EXPECT_GT(colors.size(), 1u) << "the seed picks the color";
}

TEST(CounterexampleTemplates, TwinAddsAnIdenticalObjectElsewhere) {
  const TemplateParams params;
  for (const Case& c : cases()) {
    const TemplateContext ctx = contextOf(c.parse, c.state, params);
    const TemplateEdit e = makeTemplate("twin")->apply(ctx);
    const sim::ObjectSpec& key = c.state.scene.object(ctx.key_object);
    ASSERT_EQ(e.spec.objects.size(), c.state.scene.objects.size() + 1);
    const sim::ObjectSpec& twin = e.spec.object(key.name + "_twin");
    EXPECT_EQ(twin.shape, key.shape);
    EXPECT_EQ(twin.size, key.size);
    EXPECT_EQ(twin.color, key.color);
    EXPECT_EQ(twin.rgba, key.rgba);
    EXPECT_EQ(twin.quat, key.quat);
    EXPECT_GE(std::hypot(twin.pos[0] - key.pos[0], twin.pos[1] - key.pos[1]),
              params.min_displacement);
    expectOthersUnchanged(c.state.scene, e.spec, "");  // the key too
  }
}

TEST(CounterexampleTemplates, SeedsAreReproducible) {
  const TemplateParams params;
  const Case c = cases()[1];
  for (const auto& name : templateNames()) {
    const auto t = makeTemplate(name);
    const TemplateEdit a = t->apply(contextOf(c.parse, c.state, params, 7));
    const TemplateEdit b = t->apply(contextOf(c.parse, c.state, params, 7));
    EXPECT_EQ(a.spec.hash(), b.spec.hash()) << name;
    EXPECT_NE(a.spec.hash(), c.state.scene.hash()) << name;
  }
}

TEST(CounterexampleTemplates, OrderFollowsTheParse) {
  const auto push = templateOrder(parseOf("push the red cube to the left of the blue plate"));
  EXPECT_EQ(push, (std::vector<std::string>{"position", "substitution", "scale", "color", "twin"}));
  const auto reach = templateOrder(parseOf("touch the red cube"));
  EXPECT_EQ(reach,
            (std::vector<std::string>{"substitution", "scale", "position", "color", "twin"}));
  // No color word: recoloring would not contradict it.
  const auto colorless = templateOrder(parseOf("put the ball in the bowl"));
  EXPECT_EQ(colorless, (std::vector<std::string>{"position", "substitution", "scale", "twin"}));
}

TEST(CounterexampleTemplates, UnknownTemplateNamesTheKnownOnes) {
  try {
    makeTemplate("mass");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'mass'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("substitution, scale, position, color, twin"),
              std::string::npos)
        << e.what();
  }
  for (const auto& n : templateNames()) EXPECT_EQ(makeTemplate(n)->name(), n);
}

TEST(CounterexampleTemplates, TemplatesThatCannotContradictSayWhy) {
  const TemplateParams params;
  const ExpertState s = expertStateAt("reach_yellow_ball", 3, 5);
  // No color word: color does not apply; "object": substitution does not.
  const InstructionParse colorless = parseOf("touch the ball");
  const TemplateContext ctx = contextOf(colorless, s, params);
  const auto color = makeTemplate("color");
  EXPECT_NE(color->applicable(ctx).find("names no color"), std::string::npos)
      << color->applicable(ctx);
  EXPECT_THROW(color->apply(ctx), std::invalid_argument);
  const InstructionParse generic = parseOf("touch the yellow object");
  const auto substitution = makeTemplate("substitution");
  EXPECT_NE(substitution->applicable(contextOf(generic, s, params)).find("names no shape"),
            std::string::npos);
  // A key the scene does not have.
  TemplateContext missing = contextOf(colorless, s, params);
  missing.key_object = "blue_ball";
  for (const auto& n : templateNames()) {
    EXPECT_NE(makeTemplate(n)->applicable(missing).find("'blue_ball'"), std::string::npos) << n;
    EXPECT_THROW(makeTemplate(n)->apply(missing), std::invalid_argument) << n;
  }
}

TEST(CounterexampleTemplates, NoFreePlaceIsAClearError) {
  const ExpertState open = expertStateAt("reach_red_cube", 3, 5);
  const InstructionParse p = parseOf(open.scene.instruction);
  // A table covered with pads: nowhere to move the cube or put its twin.
  ExpertState crowded = open;
  int n = 0;
  for (double x = -0.20; x <= 0.201; x += 0.1)
    for (double y = -0.14; y <= 0.141; y += 0.07) {
      sim::ObjectSpec pad = sim::poolObject("orange_pad");
      pad.name = "orange_pad_" + std::to_string(n++);
      pad.pos = {{x, y, pad.restHeight()}};
      crowded.scene.objects.push_back(pad);
    }
  crowded.scene.validate();
  const TemplateParams params;
  for (const std::string name : {"position", "twin"}) {
    try {
      makeTemplate(name)->apply(contextOf(p, crowded, params));
      FAIL() << name << ": no error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("no reachable, collision-free place"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("red_cube"), std::string::npos) << e.what();
    }
    // The open table has room.
    EXPECT_NO_THROW(makeTemplate(name)->apply(contextOf(p, open, params))) << name;
  }
}

}  // namespace
}  // namespace contrast
}  // namespace ftncfm
