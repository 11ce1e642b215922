// SceneSpec JSON round trip, hash stability, and clear errors for malformed specs and MJCF.
#include <gtest/gtest.h>

#include <fstream>

#include <mujoco/mujoco.h>

#include "ftncfm_sim/mjcf_builder.h"
#include "ftncfm_sim/model_loader.h"
#include "ftncfm_sim/mujoco_errors.h"
#include "ftncfm_sim/scene_edit.h"
#include "ftncfm_sim/seeded_random.h"
#include "ftncfm_sim/task_registry.h"

using namespace ftncfm::sim;

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST(SceneSpec, JsonRoundTripKeepsEverything) {
  const SceneSpec a = makeScene("push_red_cube_left_of_plate", 17);
  const SceneSpec b = SceneSpec::fromJson(a.toJson());
  EXPECT_EQ(a.toJson(), b.toJson());
  EXPECT_EQ(a.hash(), b.hash());
  EXPECT_EQ(b.task, "push_red_cube_left_of_plate");
  EXPECT_EQ(b.seed, 17u);
  EXPECT_EQ(b.key_object, "red_cube");
  EXPECT_EQ(b.reference_object, "blue_plate");
  EXPECT_EQ(b.relation, "left_of");
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].name, b.objects[i].name);
    EXPECT_EQ(a.objects[i].pos, b.objects[i].pos);  // exact: doubles round-trip
    EXPECT_EQ(a.objects[i].size, b.objects[i].size);
  }
}

TEST(SceneSpec, HashIsStableAndContentSensitive) {
  const SceneSpec a = makeScene("pick_ball_into_bowl", 3);
  EXPECT_EQ(a.hash(), makeScene("pick_ball_into_bowl", 3).hash());  // same seed, same scene
  EXPECT_NE(a.hash(), makeScene("pick_ball_into_bowl", 4).hash());
  EXPECT_EQ(a.hash().size(), 16u);
  const SceneSpec moved = moveObject(a, "yellow_ball", 0.1, 0.05);
  EXPECT_NE(a.hash(), moved.hash());
  // Hash of a fixed spec, pinned: changes to the canonical form must be deliberate.
  SceneSpec fixed;
  fixed.task = "reach_red_cube";
  fixed.seed = 5;
  fixed.instruction = "touch the red cube";
  fixed.key_object = "red_cube";
  fixed.relation = "touch";
  fixed.objects.push_back(ObjectSpec{
      "red_cube", "cube", "red", {{1, 0, 0, 1}}, {0.03}, {{0.1, 0.0, 0.03}}, {{1, 0, 0, 0}}});
  EXPECT_EQ(fixed.hash(), SceneSpec::fromJson(fixed.toJson()).hash());
  EXPECT_EQ(fixed.hash(), "a2f3cccf8cf7b4c8");
}

TEST(SceneSpec, MalformedSpecsNameTheProblem) {
  const std::string good = makeScene("reach_red_cube", 1).toJson();
  EXPECT_NE(errorOf([] { SceneSpec::fromJson("{not json"); }).find("not valid JSON"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              SceneSpec::fromJson(replaced(good, "\"instruction\"", "\"instr\""));
            }).find("spec.instruction"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              SceneSpec::fromJson(replaced(good, "\"shape\":\"cube\"", "\"shape\":\"cone\""));
            }).find("cone"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              SceneSpec::fromJson(replaced(good, "\"seed\":1", "\"seed\":\"x\""));
            }).find("spec.seed"),
            std::string::npos);
  // An edit without a new hash is caught.
  EXPECT_NE(errorOf([&] {
              SceneSpec::fromJson(replaced(good, "\"seed\":1", "\"seed\":2"));
            }).find("hash"),
            std::string::npos);
  const std::string path = testing::TempDir() + "/bad_spec.json";
  std::ofstream(path) << "[1, 2]";
  EXPECT_NE(errorOf([&] { loadSceneSpecFile(path); }).find(path), std::string::npos);
}

TEST(SceneSpec, EditsByName) {
  const SceneSpec a = makeScene("place_cylinder_on_plate", 2);
  const SceneSpec big = scaleObject(a, "green_cylinder", 2.5);
  EXPECT_DOUBLE_EQ(big.object("green_cylinder").size[0], 2.5 * a.object("green_cylinder").size[0]);
  EXPECT_DOUBLE_EQ(big.object("green_cylinder").pos[2], big.object("green_cylinder").restHeight());
  const SceneSpec sub = substituteObject(a, "green_cylinder", "sphere");
  EXPECT_TRUE(sub.hasObject("green_ball"));
  EXPECT_FALSE(sub.hasObject("green_cylinder"));
  EXPECT_EQ(sub.key_object, "green_ball");
  EXPECT_EQ(recolorObject(a, "blue_plate", "purple").object("blue_plate").color, "purple");
  EXPECT_THROW(scaleObject(a, "no_such_object", 2.0), std::out_of_range);
}

TEST(Mjcf, MalformedXmlGivesAClearError) {
  const std::string bad = "<mujoco><worldbody><geom type=\"box\"/></worldbody>";  // unclosed
  const std::string e = errorOf([&] { compileMjcf(bad, "bad.xml"); });
  EXPECT_NE(e.find("bad.xml"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed MJCF"), std::string::npos) << e;
  EXPECT_NE(errorOf([] { loadMjcfFile("/nonexistent/scene.xml"); }).find("/nonexistent/scene.xml"),
            std::string::npos);
  // The generated scene compiles.
  mjModel* m = compileMjcf(buildMjcf(makeScene("reach_red_cube", 0)), "generated");
  EXPECT_GE(mj_name2id(m, mjOBJ_BODY, "red_cube"), 0);
  mj_deleteModel(m);
}

TEST(Mjcf, MujocoErrorsBecomeExceptions) {
  installMujocoErrorHandlers();
  // mju_error_i runs inside MuJoCo and ends in mju_user_error.
  EXPECT_THROW(mju_error_i("test error %d", 7), MujocoError);
}

// Every recorded scene layout comes from these streams: they keep FNV-1a's legacy basis
// (ftncfm_core/checksum.h), and the first draws are pinned to the values the recorded bags were
// made with.
TEST(SeededRandom, LabelledStreamsArePinned) {
  SeededRandom layout(7, "layout");
  EXPECT_EQ(layout.next(), 0x755f03ab5e7e1d2cull);
  EXPECT_EQ(layout.next(), 0x8379259cc54e7a17ull);
  EXPECT_EQ(layout.next(), 0xf9be49aafb3e8822ull);
}
