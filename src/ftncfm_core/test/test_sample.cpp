#include <gtest/gtest.h>

#include "ftncfm_core/sample.h"

namespace ftncfm {
namespace {

TEST(SampleId, RoundTripsThroughText) {
  const SampleId id{"demo/push_red_0003.bag", 4, 17};
  EXPECT_EQ(id.str(), "demo/push_red_0003.bag/4/17");
  EXPECT_EQ(SampleId::parse(id.str()), id);
}

TEST(SampleId, RejectsMalformedText) {
  EXPECT_THROW(SampleId::parse("nobag"), std::invalid_argument);
  EXPECT_THROW(SampleId::parse("bag/x/1"), std::invalid_argument);
  EXPECT_THROW(SampleId::parse("bag/1/2z"), std::invalid_argument);
  EXPECT_THROW(SampleId::parse("/1/2"), std::invalid_argument);
}

TEST(SampleId, OrdersByBagEpisodeStep) {
  EXPECT_LT((SampleId{"a", 1, 9}), (SampleId{"a", 2, 0}));
  EXPECT_LT((SampleId{"a", 2, 0}), (SampleId{"b", 0, 0}));
  EXPECT_FALSE((SampleId{"a", 1, 1}) < (SampleId{"a", 1, 1}));
}

}  // namespace
}  // namespace ftncfm
