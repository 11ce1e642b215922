// ObservationAssembler: pairing live images and joint states by stamp or newest-of-each, the state
// in the checkpoint's order, once per stamp, restart on an older stamp.
#include <gtest/gtest.h>

#include "ftncfm_models/observation_assembler.h"

namespace {

using ftncfm::Image;
using ftncfm::models::ObservationAssembler;

Image imageOf(uint8_t value) {
  Image image;
  image.width = image.height = 2;
  image.rgb.assign(12, value);
  return image;
}

const std::vector<std::string> kJoints{"ee_x", "ee_y", "finger"};

TEST(ObservationAssembler, PairsImageAndStateOfTheSameStampOnceTheInstructionIsKnown) {
  ObservationAssembler a({"finger", "ee_x"});
  a.addImage(100, imageOf(1));
  a.addJointState(200, kJoints, {0.5, 0.25, 0.125});
  EXPECT_FALSE(a.takeComplete());  // no stamp has both
  a.addJointState(100, kJoints, {1.5, 1.25, 1.125});
  EXPECT_FALSE(a.takeComplete());  // no instruction yet
  a.setInstruction("push the red cube");
  const auto first = a.takeComplete();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->stamp_ns, 100u);
  EXPECT_EQ(first->observation.image.rgb, imageOf(1).rgb);
  EXPECT_EQ(first->observation.instruction, "push the red cube");
  // The checkpoint's order, cast to float as SimEnv::state() does.
  EXPECT_EQ(first->observation.state, (std::vector<float>{1.125f, 1.5f}));
  EXPECT_FALSE(a.takeComplete());  // each stamp once
  a.addImage(100, imageOf(9));     // a repeat of the stamp acted on is ignored
  a.addJointState(100, kJoints, {1, 1, 1});
  EXPECT_FALSE(a.takeComplete());
  a.addImage(200, imageOf(2));
  const auto second = a.takeComplete();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->stamp_ns, 200u);
  EXPECT_EQ(second->observation.state, (std::vector<float>{0.125f, 0.5f}));
}

TEST(ObservationAssembler, AnOlderStampRestartsThePairing) {
  ObservationAssembler a({"ee_x"});
  a.setInstruction("go");
  a.addImage(500, imageOf(1));
  a.addJointState(500, kJoints, {1, 2, 3});
  ASSERT_TRUE(a.takeComplete());
  a.addImage(100, imageOf(2));  // a new episode's clock
  a.addJointState(100, kJoints, {4, 5, 6});
  const auto next = a.takeComplete();
  ASSERT_TRUE(next);
  EXPECT_EQ(next->stamp_ns, 100u);
  EXPECT_EQ(next->observation.state, std::vector<float>{4.0f});
}

TEST(ObservationAssembler, LatestTakesTheNewestOfEachStream) {
  ObservationAssembler a({"ee_y"});
  a.addImage(10, imageOf(1));
  a.addJointState(20, kJoints, {0, 7, 0});
  EXPECT_FALSE(a.latest());  // no instruction
  a.setInstruction("go");
  a.addImage(30, imageOf(3));
  const auto latest = a.latest();
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->stamp_ns, 30u);
  EXPECT_EQ(latest->observation.image.rgb, imageOf(3).rgb);
  EXPECT_EQ(latest->observation.state, std::vector<float>{7.0f});
}

TEST(ObservationAssembler, KeepsAtMostMaxPendingUnmatchedEntries) {
  ObservationAssembler a({"ee_x"}, 2);
  a.setInstruction("go");
  a.addImage(1, imageOf(1));
  a.addImage(2, imageOf(2));
  a.addImage(3, imageOf(3));  // drops stamp 1
  a.addJointState(1, kJoints, {1, 0, 0});
  EXPECT_FALSE(a.takeComplete());
  a.addJointState(2, kJoints, {2, 0, 0});
  const auto taken = a.takeComplete();
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->stamp_ns, 2u);
}

TEST(ObservationAssembler, RejectsJointStatesWithoutTheCheckpointsJoints) {
  EXPECT_THROW(ObservationAssembler({}), std::invalid_argument);
  ObservationAssembler a({"wrist"});
  try {
    a.addJointState(1, kJoints, {0, 0, 0});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wrist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(a.addJointState(1, {"wrist"}, {0, 0}), std::invalid_argument);
}

}  // namespace
