// The policy adapter: batched directional derivatives through the adapter equal explicit
// per-sample gradient dot products of the policy's own training loss.
#include <gtest/gtest.h>

#include <random>

#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/policy_problem.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/policy_net.h"
#include "influence_test_data.h"

namespace ftncfm::influence {

using models::PolicyModel;
namespace {

class PolicyProblemTest : public ::testing::Test {
 protected:
  Dataset data_ = test::tinyTwoTaskDataset();
  PolicyModel model_ = PolicyModel::forData(test::tinyModelConfig(test::kFixtureModelWidth), data_,
                                            data_.train_indices, 5);
};

torch::Tensor seededDirection(int64_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  std::vector<float> values(static_cast<size_t>(n));
  for (float& v : values) v = normal(rng);
  return torch::from_blob(values.data(), {n}, torch::kFloat).clone();
}

// predict keeps the last batch it encoded (a LiSSA step asks for its minibatch many times): asked
// for the same samples again, or for others and then the first again, it gives the outputs a
// fresh encoding gives, bit for bit.
TEST_F(PolicyProblemTest, PredictReusesTheLastEncodingOnlyForTheSameSamples) {
  const auto problem = makePolicyProblem(model_, data_);
  const std::vector<size_t> a = {0, 3, 5, 7}, b = {1, 2, 4, 8};
  auto fresh = [&](const std::vector<size_t>& rows) {
    return model_.net().forward(model_.encoder().encode(data_, rows));
  };
  auto index = [](const std::vector<size_t>& rows) {
    std::vector<int64_t> r(rows.begin(), rows.end());
    return torch::tensor(r, torch::kLong);
  };
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(problem.predict(index(a)), fresh(a)));
  EXPECT_TRUE(torch::equal(problem.predict(index(a)), fresh(a)));  // reused
  EXPECT_TRUE(torch::equal(problem.predict(index(b)), fresh(b)));  // others: encoded anew
  EXPECT_FALSE(torch::equal(problem.predict(index(b)), fresh(a)));
  EXPECT_TRUE(torch::equal(problem.predict(index(a)), fresh(a)));
}

TEST_F(PolicyProblemTest, BatchedScoresEqualExplicitPerSampleGradientDotProducts) {
  const auto problem = makePolicyProblem(model_, data_);
  ASSERT_EQ(problem.size, static_cast<int64_t>(data_.samples.size()));
  ASSERT_EQ(influence::parameterCount(problem), static_cast<int64_t>(model_.parameterCount()));
  const auto u = seededDirection(influence::parameterCount(problem), 7);

  std::vector<int64_t> indices;
  for (size_t i = 0; i < data_.samples.size(); i += 3) indices.push_back(static_cast<int64_t>(i));
  const auto scores = influence::directionalDerivatives(problem, u, indices, {5});
  ASSERT_EQ(scores.size(), indices.size());

  auto& net = model_.net();
  const auto params = net.parameters();
  double largest = 0;
  std::vector<double> explicit_scores;
  for (int64_t i : indices) {
    const auto batch = model_.encoder().encode(data_, {static_cast<size_t>(i)});
    const auto loss = net.loss(batch);
    const auto grads = torch::autograd::grad({loss}, params);
    std::vector<torch::Tensor> flat;
    for (const auto& g : grads) flat.push_back(g.reshape({-1}));
    explicit_scores.push_back(torch::cat(flat).dot(u).item<double>());
    largest = std::max(largest, std::abs(explicit_scores.back()));
  }
  ASSERT_GT(largest, 0.0);
  for (size_t k = 0; k < indices.size(); ++k) {
    EXPECT_NEAR(scores[k], explicit_scores[k], 1e-4 * largest) << "sample " << indices[k];
  }
}

TEST_F(PolicyProblemTest, LossIsThePolicyTrainingMseOnNormalizedActions) {
  const auto problem = makePolicyProblem(model_, data_);
  const std::vector<size_t> some = {0, 5, 11, 30};
  const std::vector<int64_t> idx(some.begin(), some.end());
  const double adapter = influence::meanLoss(problem, influence::indexTensor(idx)).item<double>();
  EXPECT_NEAR(adapter, model_.loss(data_, some), 1e-6);
}

TEST_F(PolicyProblemTest, OutOfRangeIndexIsAClearError) {
  const auto problem = makePolicyProblem(model_, data_);
  const auto bad = influence::indexTensor({static_cast<int64_t>(data_.samples.size())});
  EXPECT_THROW(problem.predict(bad), std::out_of_range);
  EXPECT_THROW(problem.target(bad), std::out_of_range);
}

TEST_F(PolicyProblemTest, EncodedOnceGivesTheSameScoresAsEncodingEachBatch) {
  const auto problem = makePolicyProblem(model_, data_);
  const std::vector<size_t> rows = {3, 1, 20, 7, 30, 12};
  const auto encoded = makeEncodedPolicyProblem(model_, data_, rows);
  ASSERT_EQ(encoded.size, static_cast<int64_t>(rows.size()));
  const auto u = seededDirection(influence::parameterCount(problem), 9);
  const std::vector<int64_t> by_sample(rows.begin(), rows.end());
  const auto expected = influence::directionalDerivatives(problem, u, by_sample, {4});
  const auto got = influence::directionalDerivatives(encoded, u, {0, 1, 2, 3, 4, 5}, {4});
  ASSERT_EQ(got.size(), expected.size());
  for (size_t k = 0; k < got.size(); ++k) EXPECT_EQ(got[k], expected[k]) << "row " << k;
  EXPECT_THROW(encoded.predict(influence::indexTensor({6})), std::out_of_range);
}

}  // namespace
}  // namespace ftncfm::influence
