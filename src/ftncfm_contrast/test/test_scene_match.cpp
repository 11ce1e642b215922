// A parsed object finds its scene object by shape (through synonyms) and color, or says why not.
#include <gtest/gtest.h>

#include "ftncfm_contrast/scene_match.h"
#include "test_data.h"

namespace ftncfm {
namespace contrast {
namespace {

const std::vector<SceneObject> kPool = {{"red_cube", "cube", "red"},
                                        {"purple_cube", "cube", "purple"},
                                        {"green_cylinder", "cylinder", "green"},
                                        {"yellow_ball", "sphere", "yellow"},
                                        {"blue_plate", "plate", "blue"},
                                        {"white_bowl", "bowl", "white"},
                                        {"orange_pad", "pad", "orange"}};

Expected<size_t, std::string> match(const std::string& instruction) {
  const ParseResult r = testing::defaultParser().parse(instruction);
  if (!r.ok()) return r.error().reason;
  return matchSceneObject(r.value().key, kPool, testing::defaultParser().lexicon());
}

TEST(SceneMatch, SynonymsAndColorsFindTheObject) {
  EXPECT_EQ(kPool[match("pick up the yellow sphere").value()].name, "yellow_ball");
  EXPECT_EQ(kPool[match("push the violet block").value()].name, "purple_cube");
  EXPECT_EQ(kPool[match("put the bowl on the mat").value()].name, "white_bowl");
  EXPECT_EQ(kPool[match("touch the green one").value()].name, "green_cylinder");
}

TEST(SceneMatch, NoneOrSeveralIsAnError) {
  const auto none = match("push the red ball");
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error(), "no scene object is a red ball");
  const auto several = match("push the cube");
  ASSERT_FALSE(several.ok());
  EXPECT_NE(several.error().find("red_cube, purple_cube"), std::string::npos) << several.error();
}

TEST(SceneMatch, SceneNamesFollowColorShape) {
  ObjectPhrase o;
  o.noun = "cube";
  o.color = "red";
  EXPECT_EQ(sceneObjectName(o), "red_cube");
  o.noun = "alphabet soup";
  o.color = "light blue";
  EXPECT_EQ(sceneObjectName(o), "light_blue_alphabet_soup");
  o.color = "";
  o.noun = "bowl";
  EXPECT_EQ(sceneObjectName(o), "bowl");
}

}  // namespace
}  // namespace contrast
}  // namespace ftncfm
