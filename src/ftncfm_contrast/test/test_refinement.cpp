// Stage 2's weight refinement (refinement.h) against the SPEC formula.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "ftncfm_contrast/refinement.h"

namespace ftncfm::contrast {
namespace {

TEST(Refinement, HandComputedCaseAndTheFactorBounds) {
  // Two elites: differences 3 and -1, sigma = sqrt((9 + 1) / 2) = sqrt(5).
  const std::vector<double> base = {2.0, 5.0, -1.0, 4.0};
  const std::vector<EliteContrast> elites = {{1, 4.0, {1.0}}, {3, 1.0, {3.0, 1.0}}};
  const RefinedWeights r = refineWeights(base, elites);
  EXPECT_DOUBLE_EQ(r.sigma, std::sqrt(5.0));
  ASSERT_EQ(r.delta.size(), 2u);
  EXPECT_DOUBLE_EQ(r.delta[0], 3.0 / std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(r.delta[1], -1.0 / std::sqrt(5.0));  // Score_c = mean(3, 1) = 2
  EXPECT_DOUBLE_EQ(r.weights[1], 5.0 * (1.0 + std::tanh(3.0 / std::sqrt(5.0))));
  EXPECT_DOUBLE_EQ(r.weights[3], 4.0 * (1.0 + std::tanh(-1.0 / std::sqrt(5.0))));
  EXPECT_EQ(r.weights[0], 2.0);  // non-elites keep Score_base
  EXPECT_EQ(r.weights[2], -1.0);
  for (double f : r.factor) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 2.0);
  }
  // Extreme differences saturate at the bounds, never beyond.
  const RefinedWeights extreme =
      refineWeights({1.0, 1.0}, {{0, 1e6, {0.0}}, {1, -1e6, {0.0}}}, {1e3, false, 0.05});
  EXPECT_DOUBLE_EQ(extreme.factor[0], 2.0);
  EXPECT_DOUBLE_EQ(extreme.factor[1], 0.0);
}

TEST(Refinement, BetaZeroEqualHelpAndMoreHelpfulCounterexamples) {
  const std::vector<double> base = {3.0, 2.0, 1.0};
  const std::vector<EliteContrast> elites = {{0, 5.0, {1.0}}, {1, 1.0, {4.0}}, {2, 2.0, {2.0}}};
  RefinementParams flat;
  flat.beta = 0.0;
  EXPECT_EQ(refineWeights(base, elites, flat).weights, base);  // beta -> 0: Score_base
  const RefinedWeights r = refineWeights(base, elites);
  EXPECT_GT(r.weights[0], base[0]);   // the original helps more: raised
  EXPECT_LT(r.weights[1], base[1]);   // the counterexample helps more: lowered
  EXPECT_EQ(r.weights[2], base[2]);   // as much as the original: unchanged
  // All differences zero: no division by zero, nothing changes.
  const RefinedWeights same = refineWeights(base, {{0, 1.0, {1.0}}, {1, 2.0, {2.0}}});
  EXPECT_EQ(same.weights, base);
  EXPECT_EQ(same.sigma, 1.0);
}

TEST(Refinement, ProbabilitiesPerTaskSumToOneAndBadInputIsRefused) {
  const std::vector<double> w = {2.0, -1.0, 0.5, 3.0, 1.0};
  const std::vector<std::string> tasks = {"a", "a", "b", "b", "a"};
  const auto p = taskProbabilities(w, tasks, 0.05);
  double a = 0.0, b = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(p[i], 0.0);
    (tasks[i] == "a" ? a : b) += p[i];
  }
  EXPECT_NEAR(a, 1.0, 1e-12);
  EXPECT_NEAR(b, 1.0, 1e-12);
  EXPECT_GT(p[1], 0.0);  // the floor keeps a negative weight's sample in play

  EXPECT_THROW(refineWeights({1.0}, {{1, 0.0, {0.0}}}), std::invalid_argument);
  EXPECT_THROW(refineWeights({1.0}, {{0, 0.0, {}}}), std::invalid_argument);
  EXPECT_THROW(refineWeights({1.0, 1.0}, {{0, 0.0, {1.0}}, {0, 1.0, {0.0}}}),
               std::invalid_argument);
  EXPECT_THROW(refineWeights({1.0}, {{0, NAN, {0.0}}}), std::invalid_argument);
  RefinementParams bad;
  bad.beta = -1.0;
  EXPECT_THROW(refineWeights({1.0}, {}, bad), std::invalid_argument);
  EXPECT_THROW(taskProbabilities({1.0}, {}, 0.05), std::invalid_argument);
}

}  // namespace
}  // namespace ftncfm::contrast
