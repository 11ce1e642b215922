// Parameter values as the option tables read them: every scalar type as text that reads back
// exactly, lists element by element, anything else rejected with the parameter's name.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "ftncfm_ros/parameter.h"

namespace {

using Texts = std::vector<std::string>;

TEST(ParameterTexts, ScalarsBecomeTextThatReadsBack) {
  EXPECT_EQ(ftncfm_ros::parameterTexts(XmlRpc::XmlRpcValue(7), "n"), Texts{"7"});
  EXPECT_EQ(ftncfm_ros::parameterTexts(XmlRpc::XmlRpcValue(true), "b"), Texts{"true"});
  EXPECT_EQ(ftncfm_ros::parameterTexts(XmlRpc::XmlRpcValue(std::string("a b")), "s"), Texts{"a b"});
  const double lr = 5e-4 + 1e-19;  // not representable in a short decimal
  const Texts text = ftncfm_ros::parameterTexts(XmlRpc::XmlRpcValue(lr), "lr");
  ASSERT_EQ(text.size(), 1u);
  EXPECT_EQ(std::stod(text[0]), lr);
}

TEST(ParameterTexts, ListsGiveOneTextPerElement) {
  XmlRpc::XmlRpcValue list;
  list.setSize(3);
  list[0] = 8;
  list[1] = 16;
  list[2] = std::string("x");
  EXPECT_EQ(ftncfm_ros::parameterTexts(list, "channels"), (Texts{"8", "16", "x"}));
}

TEST(ParameterTexts, StructsAreRejectedByName) {
  XmlRpc::XmlRpcValue structure;
  structure["a"] = 1;
  try {
    ftncfm_ros::parameterTexts(structure, "/node/bad");
    FAIL() << "a struct parameter was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("/node/bad"), std::string::npos) << error.what();
  }
}

}  // namespace
