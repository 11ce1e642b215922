// Headless rendering: deterministic bytes, rows top-down, rebuilt states reproduce frames.
#include <gtest/gtest.h>

#include <cmath>

#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/scene_edit.h"
#include "ftncfm_sim/sim_env.h"
#include "ftncfm_sim/task_registry.h"

using namespace ftncfm;
using namespace ftncfm::sim;

namespace {

double meanAbsDiff(const Image& a, const Image& b) {
  EXPECT_EQ(a.rgb.size(), b.rgb.size());
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / std::max<size_t>(1, a.rgb.size());
}

double rowMean(const Image& im, int y) {
  double s = 0;
  for (int x = 0; x < im.width; ++x)
    for (int c = 0; c < 3; ++c) s += im.pixel(x, y)[c];
  return s / (im.width * 3);
}

}  // namespace

TEST(Rendering, SameStateSameBytes) {
  const SceneSpec spec = makeScene("pick_ball_into_bowl", 11);
  SimEnv a(spec);
  const Image first = a.render();
  EXPECT_EQ(first.width, 128);
  EXPECT_EQ(first.height, 128);
  EXPECT_EQ(first.rgb.size(), 128u * 128u * 3u);
  EXPECT_EQ(first.rgb, a.render().rgb);
  SimEnv b(spec);
  EXPECT_EQ(first.rgb, b.render().rgb);
  // And it is not a blank frame: the scene's colors are there.
  EXPECT_GT(meanAbsDiff(first, Image{128, 128, std::vector<uint8_t>(first.rgb.size(), 0)}), 30);
}

TEST(Rendering, RowsRunTopDown) {
  SimEnv env(makeScene("reach_red_cube", 0));
  const Image im = env.render();
  // The camera looks down at the table from the front: the top rows show the dark background
  // beyond the table, the bottom rows the grey table.
  EXPECT_LT(rowMean(im, 0), 30.0);
  EXPECT_GT(rowMean(im, im.height - 1), 70.0);
}

TEST(Rendering, SetStateReproducesARecordedFrame) {
  const SceneSpec spec = makeScene("place_cube_on_pad", 5);
  SimEnv recorder(spec);
  ExpertPolicy expert(&recorder);
  expert.reset(spec.instruction);
  for (int i = 0; i < 25; ++i) recorder.step(expert.act(recorder.observe()));
  const Image recorded = recorder.render();
  const std::vector<double> joints = recorder.jointPositions();
  const auto poses = recorder.objectPoses();

  SimEnv rebuilt(SceneSpec::fromJson(spec.toJson()));
  EXPECT_GT(meanAbsDiff(recorded, rebuilt.render()), 1.0);  // the episode moved things
  rebuilt.setState(joints, poses);
  EXPECT_LT(meanAbsDiff(recorded, rebuilt.render()), 1.0);
  EXPECT_EQ(recorded.rgb, rebuilt.render().rgb);
}

TEST(Rendering, ResolutionAndIntrinsics) {
  RenderOptions small;
  small.width = small.height = 64;
  SimEnv env(makeScene("reach_yellow_ball", 2), small);
  const Observation obs = env.observe();
  EXPECT_EQ(obs.image.width, 64);
  EXPECT_EQ(obs.image.height, 64);
  EXPECT_EQ(obs.instruction, env.spec().instruction);
  EXPECT_EQ(obs.state.size(), 5u);
  const CameraIntrinsics k = env.cameraIntrinsics();
  EXPECT_NEAR(k.fy, 32.0 / std::tan(20.0 * M_PI / 180.0), 1e-6);
  EXPECT_DOUBLE_EQ(k.fx, k.fy);
  EXPECT_DOUBLE_EQ(k.cx, 32.0);
  RenderOptions bogus;
  bogus.backend = "vulkan";
  EXPECT_THROW(SimEnv(makeScene("reach_yellow_ball", 2), bogus), std::invalid_argument);
}

TEST(Rendering, EditsShowInTheImage) {
  const SceneSpec spec = makeScene("place_cylinder_on_plate", 1);
  SimEnv env(spec);
  const Image before = env.render();
  env.rebuild(scaleObject(env.currentSpec(), "green_cylinder", 2.0));
  EXPECT_GT(meanAbsDiff(before, env.render()), 0.5);
  EXPECT_NEAR(env.jointPositions()[2], spec.gripper_start[2], 1e-9);  // gripper kept
}
