// Weights to sampling probabilities: the default (clip) and SPEC.md's two alternatives.
#include "ftncfm_core/sampling_probabilities.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace ftncfm {
namespace {

ProbabilityMappingParams mapping(ProbabilityMapping kind, double gamma, double temperature = 1.0) {
  ProbabilityMappingParams params;
  params.mapping = kind;
  params.gamma = gamma;
  params.temperature = temperature;
  return params;
}

double sum(const std::vector<double>& p) { return std::accumulate(p.begin(), p.end(), 0.0); }

TEST(SamplingProbabilities, ClipNormalizeAndFloor) {
  // positive mass 1 + 3 = 4: p = 0.95 * (0.25, 0, 0.75, 0) + 0.05 / 4
  const auto p = samplingProbabilities({1.0, -2.0, 3.0, 0.0}, 0.05);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_DOUBLE_EQ(p[0], 0.95 * 0.25 + 0.0125);
  EXPECT_DOUBLE_EQ(p[1], 0.0125);
  EXPECT_DOUBLE_EQ(p[2], 0.95 * 0.75 + 0.0125);
  EXPECT_DOUBLE_EQ(p[3], 0.0125);
  EXPECT_NEAR(sum(p), 1.0, 1e-15);
  for (double v : samplingProbabilities({-1.0, -2.0, 0.0}, 0.05)) EXPECT_DOUBLE_EQ(v, 1.0 / 3.0);
  const auto no_floor = samplingProbabilities({2.0, 0.0}, 0.0);
  EXPECT_DOUBLE_EQ(no_floor[0], 1.0);
  EXPECT_DOUBLE_EQ(no_floor[1], 0.0);
  EXPECT_TRUE(samplingProbabilities({}, 0.05).empty());
  EXPECT_THROW(samplingProbabilities({1.0}, 1.5), std::invalid_argument);
  EXPECT_THROW(samplingProbabilities({1.0}, -0.1), std::invalid_argument);
  EXPECT_THROW(samplingProbabilities({NAN}, 0.05), std::invalid_argument);
}

TEST(SamplingProbabilities, TheDefaultParamsAreTheClipMapping) {
  const std::vector<double> w = {0.3, -1.0, 2.0, 0.7};
  EXPECT_EQ(samplingProbabilities(w, ProbabilityMappingParams{}), samplingProbabilities(w));
  EXPECT_EQ(samplingProbabilities(w, mapping(ProbabilityMapping::kClip, 0.3)),
            samplingProbabilities(w, 0.3));
}

TEST(SamplingProbabilities, ShiftMinKeepsNegativeWeightsOrdered) {
  // w - min = (3, 0, 5, 2), total 10
  const auto p =
      samplingProbabilities({1.0, -2.0, 3.0, 0.0}, mapping(ProbabilityMapping::kShiftMin, 0.0));
  EXPECT_DOUBLE_EQ(p[0], 0.3);
  EXPECT_DOUBLE_EQ(p[1], 0.0);
  EXPECT_DOUBLE_EQ(p[2], 0.5);
  EXPECT_DOUBLE_EQ(p[3], 0.2);
  // Where clip gives uniform (all negative), shift_min still ranks.
  const auto negative =
      samplingProbabilities({-1.0, -3.0}, mapping(ProbabilityMapping::kShiftMin, 0.0));
  EXPECT_DOUBLE_EQ(negative[0], 1.0);
  for (double v :
       samplingProbabilities({4.0, 4.0, 4.0}, mapping(ProbabilityMapping::kShiftMin, 0.1)))
    EXPECT_DOUBLE_EQ(v, 1.0 / 3.0);
}

TEST(SamplingProbabilities, SoftmaxIsInUnitsOfTheWeightsStd) {
  // w = (0, 2): mean 1, std 1; at temperature 1 the ratio is e^2.
  const auto p = samplingProbabilities({0.0, 2.0}, mapping(ProbabilityMapping::kSoftmax, 0.0, 1.0));
  EXPECT_NEAR(p[1] / p[0], std::exp(2.0), 1e-12);
  EXPECT_NEAR(sum(p), 1.0, 1e-15);
  // The same weights at any scale give the same p; a higher temperature flattens it.
  EXPECT_EQ(p, samplingProbabilities({0.0, 2e-6}, mapping(ProbabilityMapping::kSoftmax, 0.0, 1.0)));
  const auto warm =
      samplingProbabilities({0.0, 2.0}, mapping(ProbabilityMapping::kSoftmax, 0.0, 4.0));
  EXPECT_NEAR(warm[1] / warm[0], std::exp(0.5), 1e-12);
  // The floor applies after the softmax.
  const auto floored =
      samplingProbabilities({0.0, 2.0}, mapping(ProbabilityMapping::kSoftmax, 0.5, 1.0));
  EXPECT_NEAR(floored[0], 0.5 * p[0] + 0.25, 1e-15);
  // No overflow for large standardized gaps; equal weights are uniform.
  const auto sharp = samplingProbabilities({0.0, 0.0, 0.0, 1000.0},
                                           mapping(ProbabilityMapping::kSoftmax, 0.0, 0.01));
  EXPECT_DOUBLE_EQ(sharp[3], 1.0);
  for (double v : samplingProbabilities({5.0, 5.0}, mapping(ProbabilityMapping::kSoftmax, 0.0)))
    EXPECT_DOUBLE_EQ(v, 0.5);
  EXPECT_THROW(samplingProbabilities({1.0, 2.0}, mapping(ProbabilityMapping::kSoftmax, 0.05, 0.0)),
               std::invalid_argument);
}

// One check of the options for every caller (the distill job refuses them before it loads
// anything): the temperature must be valid whatever the mapping.
TEST(SamplingProbabilities, ValidateNamesTheBadField) {
  EXPECT_NO_THROW(validate(mapping(ProbabilityMapping::kShiftMin, 0.05)));
  const auto message = [](const ProbabilityMappingParams& params) {
    try {
      validate(params);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(message(mapping(ProbabilityMapping::kClip, 1.5)).find("gamma"), std::string::npos);
  EXPECT_NE(message(mapping(ProbabilityMapping::kClip, 0.05, 0.0)).find("temperature"),
            std::string::npos);
  EXPECT_NE(message(mapping(ProbabilityMapping::kClip, 0.05, INFINITY)).find("temperature"),
            std::string::npos);
  EXPECT_THROW(samplingProbabilities({1.0}, mapping(ProbabilityMapping::kClip, 0.05, -1.0)),
               std::invalid_argument);
}

TEST(SamplingProbabilities, MappingNamesRoundTrip) {
  for (auto kind :
       {ProbabilityMapping::kClip, ProbabilityMapping::kShiftMin, ProbabilityMapping::kSoftmax}) {
    EXPECT_EQ(parseProbabilityMapping(toString(kind)), kind);
  }
  EXPECT_THROW(parseProbabilityMapping("exp"), std::invalid_argument);
}

}  // namespace
}  // namespace ftncfm
