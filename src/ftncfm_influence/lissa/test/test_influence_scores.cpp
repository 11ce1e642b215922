// Batched directional derivatives, Score_base against exact influence and leave-one-out
// retraining, sharded scoring and the per-task Stage 1 pipeline.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "ftncfm_influence/base_influence.h"
#include "ftncfm_influence/elite_selection.h"
#include "ftncfm_influence/rank_statistics.h"
#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/influence_validation.h"
#include "ftncfm_influence/reference_solvers.h"
#include "ftncfm_influence/synthetic_problems.h"

namespace fi = ftncfm::influence;

namespace {

fi::SyntheticProblem trained(fi::SyntheticProblem s) {
  fi::AdamSpec adam;
  adam.steps = 300;
  fi::trainAdam(s.problem, s.train, adam);
  return s;
}

std::vector<double> explicitDot(const fi::RegressionProblem& problem,
                                const std::vector<int64_t>& indices, const at::Tensor& u) {
  auto d = fi::perSampleGradients(problem, indices).to(at::kDouble).mv(u.to(at::kDouble));
  return std::vector<double>(d.data_ptr<double>(), d.data_ptr<double>() + d.numel());
}

void expectClose(const std::vector<double>& a, const std::vector<double>& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  double scale = 0.0;
  for (double x : b) scale = std::max(scale, std::abs(x));
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], tolerance * scale) << i;
}

// Fraction of a's top 5 % (one task) that is also in b's.
double eliteOverlap(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<int64_t> one_task(a.size(), 0);
  const auto ea = fi::selectElites(a, one_task, 0.05), eb = fi::selectElites(b, one_task, 0.05);
  const std::set<int64_t> in_a(ea.begin(), ea.end());
  size_t shared = 0;
  for (auto e : eb) shared += in_a.count(e);
  return static_cast<double>(shared) / static_cast<double>(ea.size());
}

fi::ScoringOptions withMethod(fi::ScoringMethod method, int64_t chunk_size = 256) {
  fi::ScoringOptions options;
  options.method = method;
  options.chunk_size = chunk_size;
  return options;
}

}  // namespace

TEST(DirectionalDerivative, EqualsExplicitPerSampleGradientDots) {
  for (const auto& s : {fi::makeMlpProblem({}), fi::makeConvMlpProblem({})}) {
    const auto u = at::randn({fi::parameterCount(s.problem)});
    fi::ScoringOptions options;
    options.chunk_size = 7;  // several chunks and a ragged last one
    expectClose(fi::directionalDerivatives(s.problem, u, s.train, options),
                explicitDot(s.problem, s.train, u), 1e-5);
  }
}

TEST(DirectionalDerivative, GradientDotProductsUseMeanTestGradient) {
  const auto s = fi::makeMlpProblem({});
  auto g_test = fi::perSampleGradients(s.problem, s.validation).mean(0);
  expectClose(fi::gradientDotProducts(s.problem, s.validation, s.train),
              explicitDot(s.problem, s.train, g_test), 1e-5);
}

TEST(DirectionalDerivative, RejectsWrongDirection) {
  const auto s = fi::makeMlpProblem({});
  EXPECT_THROW(fi::directionalDerivatives(s.problem, at::zeros({3}), s.train),
               std::invalid_argument);
}

TEST(ScoreBase, MatchesExactInfluenceOnSmallNets) {
  fi::LissaParams p;  // minibatch 32 as in production, deep and repeated for a tight estimate
  p.depth = 300;
  p.repeats = 2;
  EXPECT_GE(fi::scoreExactPearson(trained(fi::makeMlpProblem({})), p), 0.99);
  EXPECT_GE(fi::scoreExactPearson(trained(fi::makeConvMlpProblem({})), p), 0.99);
}

TEST(ScoreBase, PredictsRidgeLeaveOneOutRetraining) {
  const auto ridge = fi::makeRidgeProblem({});
  fi::LissaParams p;
  p.depth = 400;
  p.damping = 1e-4;
  p.minibatch_size = static_cast<int64_t>(ridge.train.size());
  EXPECT_GE(fi::ridgeLooSpearman(ridge, p), 0.9);
}

TEST(Sharding, AlignedShardsAreBitwiseIdenticalOthersClose) {
  const auto s = fi::makeMlpProblem({});
  const auto u = at::randn({fi::parameterCount(s.problem)});
  fi::ScoringOptions options;
  options.chunk_size = 8;
  const auto whole = fi::directionalDerivatives(s.problem, u, s.train, options);
  const auto n = static_cast<int64_t>(s.train.size());
  for (int64_t shards : {1, 2, 3, 5, 64}) {
    auto plan = fi::planShards(n, shards, options.chunk_size);
    ASSERT_EQ(plan.front().begin, 0);
    ASSERT_EQ(plan.back().end, n);
    std::vector<double> joined;
    for (const auto& shard : plan) {
      EXPECT_EQ(shard.begin % options.chunk_size, 0);
      std::vector<int64_t> part(s.train.begin() + shard.begin, s.train.begin() + shard.end);
      auto scores = fi::directionalDerivatives(s.problem, u, part, options);
      joined.insert(joined.end(), scores.begin(), scores.end());
    }
    EXPECT_EQ(joined, whole) << shards << " shards";  // bitwise
  }
  // Shards off the grid change batch layouts: equal to float round-off.
  std::vector<double> joined;
  for (int64_t begin = 0; begin < n; begin += 13) {
    std::vector<int64_t> part(s.train.begin() + begin, s.train.begin() + std::min(n, begin + 13));
    auto scores = fi::directionalDerivatives(s.problem, u, part, options);
    joined.insert(joined.end(), scores.begin(), scores.end());
  }
  expectClose(joined, whole, 1e-6);
}

TEST(Sharding, PlanCoversListInWholeChunks) {
  auto plan = fi::planShards(100, 3, 8);  // 13 chunks -> 5, 4, 4
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[0].end, 40);
  EXPECT_EQ(plan[1].begin, 40);
  EXPECT_EQ(plan[1].end, 72);
  EXPECT_EQ(plan[2].end, 100);
  EXPECT_EQ(fi::planShards(10, 5, 8).size(), 2u);  // never an empty shard
  EXPECT_TRUE(fi::planShards(0, 4, 8).empty());
  EXPECT_THROW(fi::planShards(10, 0, 8), std::invalid_argument);
}

TEST(BaseInfluence, PerTaskScoresAndElites) {
  auto s = trained(fi::makeMlpProblem({}));
  // Two "tasks" splitting the training and validation samples.
  fi::TaskSamples a{"a", {}, {}}, b{"b", {}, {}};
  for (auto i : s.train) (i % 2 ? b : a).scored.push_back(i);
  for (auto i : s.validation) (i % 2 ? b : a).validation.push_back(i);
  fi::BaseInfluenceParams params;
  params.lissa.seed = 11;
  auto result = fi::computeBaseInfluence(s.problem, s.train, {a, b}, params);
  ASSERT_EQ(result.size(), 2u);
  for (size_t t = 0; t < 2; ++t) {
    const auto& task = t == 0 ? a : b;
    const auto& r = result[t];
    EXPECT_EQ(r.task, task.task);
    ASSERT_EQ(r.scores.size(), task.scored.size());
    // s_val is task t's own LiSSA solve with seed + t, scored by the batched derivative.
    auto lissa = params.lissa;
    lissa.seed = 11 + t;
    auto expected = fi::taskInverseHvp(s.problem, s.train, task.validation, lissa);
    EXPECT_TRUE(at::equal(expected.solution, r.s_val));
    expectClose(r.scores, explicitDot(s.problem, task.scored, r.s_val), 1e-5);
    // 5 % of 48 rounds to 2: the two highest scores, best first.
    ASSERT_EQ(r.elites.size(), 2u);
    auto sorted = r.scores;
    std::sort(sorted.rbegin(), sorted.rend());
    for (size_t e = 0; e < 2; ++e) {
      auto pos =
          std::find(task.scored.begin(), task.scored.end(), r.elites[e]) - task.scored.begin();
      EXPECT_EQ(r.scores[static_cast<size_t>(pos)], sorted[e]);
    }
  }
}

// The fast methods against the double-backward scores (issue 16's acceptance, on small models):
// forward mode equal within float rounding (1e-5 of the largest score), the central difference at
// the default step Pearson >= 0.9999 and top-5 % elite overlap >= 0.99.
TEST(ScoringMethod, ForwardModeEqualsExact) {
  for (const auto& s : {trained(fi::makeMlpProblem({})), trained(fi::makeConvMlpProblem({}))}) {
    const auto u = fi::meanLossGradient(s.problem, s.validation);
    const auto exact = fi::directionalDerivatives(s.problem, u, s.train,
                                                  withMethod(fi::ScoringMethod::kExact, 7));
    expectClose(fi::directionalDerivatives(s.problem, u, s.train,
                                           withMethod(fi::ScoringMethod::kForward, 7)),
                exact, 1e-5);
  }
}

TEST(ScoringMethod, CentralDifferenceAgreesWithExactAndRestoresParameters) {
  for (auto spec_seed : {0, 1}) {
    fi::MlpSpec mlp;
    mlp.seed = spec_seed;
    mlp.train_samples = 400;
    fi::ConvMlpSpec conv;
    conv.seed = spec_seed;
    conv.train_samples = 200;
    for (const auto& s : {trained(fi::makeMlpProblem(mlp)), trained(fi::makeConvMlpProblem(conv))}) {
      const auto u = fi::meanLossGradient(s.problem, s.validation) * 37.0;  // any length
      const auto theta = fi::flatParameters(s.problem);
      const auto exact =
          fi::directionalDerivatives(s.problem, u, s.train, withMethod(fi::ScoringMethod::kExact));
      const auto difference = fi::directionalDerivatives(
          s.problem, u, s.train, withMethod(fi::ScoringMethod::kCentralDifference));
      EXPECT_TRUE(at::equal(fi::flatParameters(s.problem), theta)) << s.description;
      EXPECT_GE(fi::pearsonCorrelation(exact, difference), 0.9999) << s.description;
      EXPECT_GE(eliteOverlap(exact, difference), 0.99) << s.description;
      // A step far too large is visibly wrong: the check above can fail.
      auto coarse = withMethod(fi::ScoringMethod::kCentralDifference);
      coarse.relative_step = 0.5;
      EXPECT_LT(fi::pearsonCorrelation(
                    exact, fi::directionalDerivatives(s.problem, u, s.train, coarse)),
                0.9999)
          << s.description;
    }
  }
}

TEST(ScoringMethod, EveryMethodShardsBitwiseAndZeroDirectionScoresZero) {
  const auto s = fi::makeConvMlpProblem({});
  const auto u = at::randn({fi::parameterCount(s.problem)});
  for (auto method : {fi::ScoringMethod::kExact, fi::ScoringMethod::kForward,
                      fi::ScoringMethod::kCentralDifference}) {
    const auto options = withMethod(method, 8);
    const auto whole = fi::directionalDerivatives(s.problem, u, s.train, options);
    std::vector<double> joined;
    for (const auto& shard : fi::planShards(static_cast<int64_t>(s.train.size()), 3, 8)) {
      std::vector<int64_t> part(s.train.begin() + shard.begin, s.train.begin() + shard.end);
      const auto scores = fi::directionalDerivatives(s.problem, u, part, options);
      joined.insert(joined.end(), scores.begin(), scores.end());
    }
    EXPECT_EQ(joined, whole) << fi::scoringMethodName(method);
    const auto zero = fi::directionalDerivatives(s.problem, at::zeros_like(u), s.train, options);
    EXPECT_EQ(zero, std::vector<double>(s.train.size(), 0.0)) << fi::scoringMethodName(method);
  }
}

TEST(ScoringMethod, NamesRoundTripAndBadOptionsAreRefused) {
  for (auto method : {fi::ScoringMethod::kExact, fi::ScoringMethod::kForward,
                      fi::ScoringMethod::kCentralDifference}) {
    EXPECT_EQ(fi::scoringMethodFromName(fi::scoringMethodName(method)), method);
  }
  EXPECT_THROW(fi::scoringMethodFromName("backward"), std::invalid_argument);
  const auto s = fi::makeMlpProblem({});
  const auto u = at::randn({fi::parameterCount(s.problem)});
  auto options = withMethod(fi::ScoringMethod::kCentralDifference);
  options.relative_step = 0.0;
  EXPECT_THROW(fi::directionalDerivatives(s.problem, u, s.train, options), std::invalid_argument);
  options = withMethod(fi::ScoringMethod::kForward, 0);
  EXPECT_THROW(fi::directionalDerivatives(s.problem, u, s.train, options), std::invalid_argument);
}
