#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_models/training.h"

namespace ftncfm::models {
namespace {

class TrainingTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return directory_.file(name); }

  // Runs `config` with training states every `every` steps, cancelled at step `at`; returns the
  // state it left behind.
  std::string interruptedAt(const Dataset& data, const TrainingConfig& config, int64_t at,
                            int64_t every) const {
    auto first = config;
    first.checkpoint_path = path("state.ckpt");
    first.checkpoint_every = every;
    CancelToken cancel;
    EXPECT_THROW(train(
                     data, first,
                     [&](const TrainingProgress& p) {
                       if (p.step == at) cancel.cancel();
                     },
                     &cancel),
                 Cancelled);
    return first.checkpoint_path;
  }

  static TrainingConfig tinyConfig() {
    TrainingConfig config;
    config.model = test::tinyModelConfig();
    config.batch_size = 16;
    config.learning_rate = 3e-3;
    config.print_progress = false;
    config.log_every = 5;
    config.eval_every = 5;
    return config;
  }

  test::TempDir directory_{"training", test::TempDir::kPerTest};
};

// 16 samples: 4 scenes with 4 colored blocks each, one sample per block with the instruction
// naming it. State and gripper are the same everywhere, so the action (the step to the named
// block) is only predictable from the instruction word together with the image.
Dataset groundingSet() {
  const char* names[4] = {"red", "green", "blue", "yellow"};
  const uint8_t rgb[4][3] = {{220, 30, 30}, {30, 200, 40}, {40, 60, 230}, {230, 210, 30}};
  std::mt19937 rng(3);
  Dataset data;
  data.state_names = {"gripper_x", "gripper_y"};
  data.action_names = {"dx", "dy"};
  data.control_rate_hz = 10.0;
  for (uint32_t scene = 0; scene < 4; ++scene) {
    Image image;
    image.width = image.height = 16;
    image.rgb.assign(16 * 16 * 3, 110);
    std::vector<int> cells = {0, 1, 2, 3, 4, 5, 6, 7, 8};  // a 3x3 grid of 5x5-pixel cells
    std::shuffle(cells.begin(), cells.end(), rng);
    std::vector<std::pair<int, int>> corners;
    for (int c = 0; c < 4; ++c) {
      const int x0 = 1 + 5 * (cells[c] % 3), y0 = 1 + 5 * (cells[c] / 3);
      corners.emplace_back(x0, y0);
      for (int y = y0; y < y0 + 3; ++y) {
        for (int x = x0; x < x0 + 3; ++x) std::copy_n(rgb[c], 3, image.pixel(x, y));
      }
    }
    for (uint32_t c = 0; c < 4; ++c) {
      Sample sample;
      sample.id = {"grounding.bag", scene, c};
      sample.obs.image = image;
      sample.obs.instruction = std::string("push the ") + names[c] + " block";
      sample.task = sample.obs.instruction;
      sample.obs.state = {0.5f, 0.5f};
      sample.action = {(corners[c].first + 1) / 16.f - 0.5f, (corners[c].second + 1) / 16.f - 0.5f};
      data.train_indices.push_back(data.samples.size());
      data.samples.push_back(std::move(sample));
    }
  }
  return data;
}

TEST_F(TrainingTest, PolicyOverfitsATinySetByGroundingTheInstruction) {
  const Dataset data = groundingSet();
  ASSERT_EQ(data.train_indices.size(), 16u);
  auto config = tinyConfig();
  config.budget_steps = 200;
  config.eval_every = 200;
  config.learning_rate = 5e-3;
  const auto before = PolicyModel::forData(config.model, data, data.train_indices, config.seed);
  const double initial = before.loss(data, data.train_indices);
  const auto result = train(data, config);
  const double final_loss = result.model.loss(data, data.train_indices);
  EXPECT_EQ(result.steps, 200);
  EXPECT_EQ(result.stop_reason, "budget");
  EXPECT_GT(initial, 0.3);
  EXPECT_LT(final_loss, 0.01) << "initial " << initial;
  EXPECT_TRUE(std::isnan(result.final_val_loss));  // no validation split
}

TEST_F(TrainingTest, ResumeFromCheckpointIsBitwiseExact) {
  const Dataset data = test::tinyDataset(6, 8, 1);  // 40 training samples: the order reshuffles
  auto config = tinyConfig();
  config.budget_steps = 12;
  config.augment_shift_pixels = 1;  // draws from the loop's RNG
  config.model.dropout = 0.1;       // draws from torch's generator
  const auto uninterrupted = train(data, config);

  const std::string state = interruptedAt(data, config, 5, 5);
  // Disturb the global RNG in between, as other work in the process would.
  (void)PolicyModel::forData(config.model, data, data.train_indices, 1234);

  auto second = config;
  second.resume_from = state;
  const auto resumed = train(data, second);
  EXPECT_EQ(resumed.steps, 12);
  EXPECT_EQ(resumed.model.flatParameters(), uninterrupted.model.flatParameters());
  EXPECT_EQ(resumed.final_val_loss, uninterrupted.final_val_loss);
  ASSERT_EQ(resumed.evaluations.size(), uninterrupted.evaluations.size());
  for (size_t i = 0; i < resumed.evaluations.size(); ++i) {
    EXPECT_EQ(resumed.evaluations[i].val_loss, uninterrupted.evaluations[i].val_loss);
  }
}

TEST_F(TrainingTest, SameSeedSameResultOtherSeedDiffers) {
  const Dataset data = test::tinyDataset(4, 6, 1);
  auto config = tinyConfig();
  config.budget_steps = 6;
  config.augment_shift_pixels = 1;
  const auto a = train(data, config);
  const auto b = train(data, config);
  config.seed = 2;
  const auto c = train(data, config);
  EXPECT_EQ(a.model.flatParameters(), b.model.flatParameters());
  EXPECT_EQ(a.final_val_loss, b.final_val_loss);
  EXPECT_NE(a.model.flatParameters(), c.model.flatParameters());
}

// restore_best keeps the weights of the best evaluation: exactly the weights of the same run
// stopped at that step, and the same again after an interruption and a resume.
TEST_F(TrainingTest, RestoreBestKeepsTheBestEvaluationsWeights) {
  const Dataset data = test::tinyDataset(6, 8, 1);
  auto config = tinyConfig();
  config.budget_steps = 40;
  config.eval_every = 2;
  config.learning_rate = 2e-2;  // a noisy validation curve: its minimum is not the last step
  const auto plain = train(data, config);
  config.restore_best = true;
  const auto best = train(data, config);
  EXPECT_EQ(best.steps, 40);
  EXPECT_EQ(best.final_val_loss, plain.final_val_loss);  // the training itself is unchanged
  int64_t best_step = 0;
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& e : best.evaluations) {
    if (e.val_loss < lowest) {
      lowest = e.val_loss;
      best_step = e.step;
    }
  }
  ASSERT_LT(best_step, 40) << "the setup must overfit for the test to mean anything";
  EXPECT_EQ(best.restored_step, best_step);
  EXPECT_EQ(best.best_val_loss, lowest);
  EXPECT_EQ(plain.restored_step, 0);
  EXPECT_NE(best.model.flatParameters(), plain.model.flatParameters());
  auto stopped = config;
  stopped.restore_best = false;
  stopped.budget_steps = best_step;
  EXPECT_EQ(best.model.flatParameters(), train(data, stopped).model.flatParameters());

  const std::string state = interruptedAt(data, config, best_step + 2, 2);
  auto resumed_config = config;
  resumed_config.resume_from = state;
  const auto resumed = train(data, resumed_config);
  EXPECT_EQ(resumed.restored_step, best_step);
  EXPECT_EQ(resumed.model.flatParameters(), best.model.flatParameters());
  resumed_config.restore_best =
      false;  // the state kept the best weights: a plain run may not use it
  try {
    train(data, resumed_config);
    FAIL() << "no throw";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("restore_best on"), std::string::npos) << error.what();
  }
}

TEST_F(TrainingTest, StopsByTheConvergenceRuleAndReportsProgress) {
  const Dataset data = test::tinyDataset(4, 6, 1);
  auto config = tinyConfig();
  config.max_steps = 400;
  config.eval_every = 2;
  config.patience = 2;
  config.min_relative_improvement = 0.9;  // demands a 10x drop per evaluation: stops early
  std::vector<TrainingProgress> reports;
  const auto result = train(data, config, [&](const TrainingProgress& p) { reports.push_back(p); });
  EXPECT_EQ(result.stop_reason, "converged");
  // The first evaluation sets the reference; two without a 90 % drop end the run at step 6.
  EXPECT_EQ(result.steps, 6);
  ASSERT_EQ(result.evaluations.size(), 3u);
  EXPECT_GT(result.seconds, 0.0);
  EXPECT_TRUE(std::isfinite(result.best_val_loss));
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.back().step, 6);
  EXPECT_EQ(reports.back().total_steps, 400);
  EXPECT_DOUBLE_EQ(reports.back().learning_rate, 3e-3);
  EXPECT_GT(reports.back().samples_per_second, 0.0);
  EXPECT_TRUE(std::isfinite(reports.back().train_loss));
  EXPECT_TRUE(std::isfinite(reports.back().val_loss));

  config.max_steps = 8;
  config.min_relative_improvement = 0.0;
  config.patience = 100;
  EXPECT_EQ(train(data, config).stop_reason, "step_cap");
}

// The decay replaces the first stop: the weights handed out before it are exactly the result of
// the same run without a decay, and the rate afterwards is lr x factor.
TEST_F(TrainingTest, LearningRateDecaysAtThePlateauInsteadOfStopping) {
  const Dataset data = test::tinyDataset(4, 6, 1);
  auto config = tinyConfig();
  config.max_steps = 400;
  config.eval_every = 2;
  config.patience = 2;
  config.min_relative_improvement = 0.9;  // a plateau at step 6 (see the test above)
  const auto constant = train(data, config);
  ASSERT_EQ(constant.steps, 6);

  config.lr_decays = 1;
  config.lr_decay_factor = 0.25;
  std::vector<float> before;
  int64_t decay_step = 0;
  config.before_lr_decay = [&](const PolicyModel& model, int64_t step, int decay) {
    EXPECT_EQ(decay, 1);
    before = model.flatParameters();
    decay_step = step;
  };
  std::vector<TrainingProgress> reports;
  const auto decayed =
      train(data, config, [&](const TrainingProgress& p) { reports.push_back(p); });
  EXPECT_EQ(decay_step, 6);
  EXPECT_EQ(before, constant.model.flatParameters());
  EXPECT_EQ(decayed.lr_decay_steps, (std::vector<int64_t>{6}));
  EXPECT_EQ(decayed.stop_reason, "converged");  // the rule fires again, no decay left
  EXPECT_EQ(decayed.steps, 10);                 // two more evaluations without a 90 % drop
  EXPECT_NE(decayed.model.flatParameters(), constant.model.flatParameters());
  ASSERT_FALSE(reports.empty());
  EXPECT_DOUBLE_EQ(reports.front().learning_rate, 3e-3);
  EXPECT_DOUBLE_EQ(reports.back().learning_rate, 3e-3 * 0.25);
}

TEST_F(TrainingTest, LatestDecayStepAndResumeAcrossTheDecay) {
  const Dataset data = test::tinyDataset(6, 8, 1);
  auto config = tinyConfig();
  config.max_steps = 14;
  config.patience = 100;  // never a plateau: only the latest step decays
  config.lr_decays = 2;
  config.lr_decay_latest_step = 7;
  const auto uninterrupted = train(data, config);
  EXPECT_EQ(uninterrupted.lr_decay_steps, (std::vector<int64_t>{7}));
  EXPECT_EQ(uninterrupted.stop_reason, "step_cap");

  auto second = config;
  second.resume_from = interruptedAt(data, config, 10, 10);
  const auto resumed = train(data, second);
  EXPECT_EQ(resumed.lr_decay_steps, uninterrupted.lr_decay_steps);
  EXPECT_EQ(resumed.model.flatParameters(), uninterrupted.model.flatParameters());

  second.lr_decay_latest_step = 8;  // another schedule cannot continue this run
  EXPECT_THROW(train(data, second), std::runtime_error);
  config.lr_decay_factor = 1.0;
  EXPECT_THROW(train(data, config), std::invalid_argument);
}

TEST_F(TrainingTest, TrainsOnASubsetValidatedOnAnotherDataSet) {
  const Dataset real = test::tinyDataset(4, 6, 1);
  const Dataset coreset = test::tinyDataset(2, 2, 0, 5);
  auto config = tinyConfig();
  config.budget_steps = 3;
  const auto result = train(TrainingSet::all(coreset, &real), config);
  EXPECT_TRUE(std::isfinite(result.final_val_loss));
  EXPECT_DOUBLE_EQ(result.final_val_loss, result.model.loss(real, real.validation_indices));
  EXPECT_EQ(guideBudgetSteps(1000), 100);
  EXPECT_EQ(guideBudgetSteps(3), 1);
}

TEST_F(TrainingTest, RejectsMismatchedResumeAndBadConfig) {
  const Dataset data = test::tinyDataset(4, 6, 1);
  auto config = tinyConfig();
  config.budget_steps = 2;
  config.checkpoint_path = path("state.ckpt");
  const auto result = train(data, config);
  result.model.save(path("policy.ckpt"));

  auto resume = tinyConfig();
  resume.resume_from = path("policy.ckpt");  // a policy, not a training state
  EXPECT_THROW(train(data, resume), std::runtime_error);
  resume.resume_from = path("state.ckpt");
  resume.batch_size = 8;
  try {
    train(data, resume);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("batch_size"), std::string::npos) << error.what();
  }
  resume.batch_size = 16;
  resume.learning_rate = 1e-3;
  try {
    train(data, resume);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("learning_rate"), std::string::npos) << error.what();
  }
  auto bad = tinyConfig();
  bad.patience = 0;
  EXPECT_THROW(train(data, bad), std::invalid_argument);
}

std::string resumeError(const TrainingSet& set, const TrainingConfig& config) {
  try {
    train(set, config);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

// All training samples of `data` but one (the first or the last).
TrainingSet allButOne(const Dataset& data, bool first) {
  TrainingSet set = TrainingSet::split(data);
  set.train_indices.erase(first ? set.train_indices.begin() : set.train_indices.end() - 1);
  return set;
}

// Issue 15: a state resumes only on the data set (by id), the samples and the seed it was written
// with; another data set or other samples of the same count, or another seed, are refused, not
// continued silently.
TEST_F(TrainingTest, AResumeChecksTheDataSetTheSamplesAndTheSeed) {
  const Dataset data = test::tinyDataset(4, 6, 1);
  auto config = tinyConfig();
  config.budget_steps = 2;
  config.checkpoint_path = path("state.ckpt");
  train(allButOne(data, false), config);

  auto resume = tinyConfig();
  resume.budget_steps = 4;
  resume.resume_from = path("state.ckpt");
  const Dataset other = test::tinyDataset(4, 6, 1, 2);  // the same counts, other samples
  const std::string error = resumeError(allButOne(other, false), resume);
  EXPECT_NE(error.find("it was trained on data set " + datasetId(data)), std::string::npos)
      << error;
  EXPECT_NE(error.find("this run is on " + datasetId(other)), std::string::npos) << error;
  EXPECT_NE(resumeError(allButOne(data, true), resume).find("other train or validation samples"),
            std::string::npos)
      << resumeError(allButOne(data, true), resume);
  resume.seed = 2;
  EXPECT_NE(resumeError(allButOne(data, false), resume).find("it was trained with seed 1, not 2"),
            std::string::npos)
      << resumeError(allButOne(data, false), resume);
  resume.seed = 1;
  EXPECT_EQ(resumeError(allButOne(data, false), resume), "");
}

// Per-sample loss weights (importance weights of a coreset): one weight per training sample.
std::vector<double> variedWeights(const TrainingSet& set, double scale) {
  std::vector<double> weights;
  for (size_t i = 0; i < set.train_indices.size(); ++i) weights.push_back(scale * (1 + i % 3));
  return weights;
}

TEST_F(TrainingTest, EqualSampleWeightsGiveExactlyTheUnweightedRun) {
  const Dataset data = test::tinyDataset(6, 8, 1);
  auto config = tinyConfig();
  config.budget_steps = 12;
  const auto unweighted = train(data, config);
  TrainingSet set = TrainingSet::split(data);
  set.train_weights.assign(set.train_indices.size(), 2.5);
  const auto weighted = train(set, config);
  EXPECT_EQ(weighted.model.flatParameters(), unweighted.model.flatParameters());
  EXPECT_EQ(weighted.final_val_loss, unweighted.final_val_loss);
}

TEST_F(TrainingTest, SampleWeightsChangeTheTrainingAndOnlyTheirRatiosCount) {
  const Dataset data = test::tinyDataset(6, 8, 1);
  auto config = tinyConfig();
  config.budget_steps = 12;
  const auto unweighted = train(data, config);
  TrainingSet set = TrainingSet::split(data);
  set.train_weights = variedWeights(set, 1.0);
  const auto weighted = train(set, config);
  EXPECT_NE(weighted.model.flatParameters(), unweighted.model.flatParameters());
  // The loss is sum w l / sum w: weights x 4 (exact in floating point) train the same bits.
  set.train_weights = variedWeights(set, 4.0);
  EXPECT_EQ(train(set, config).model.flatParameters(), weighted.model.flatParameters());
}

TEST_F(TrainingTest, AZeroOrMissingSampleWeightIsRefusedNamingTheSample) {
  const Dataset data = test::tinyDataset(4, 6, 1);
  auto config = tinyConfig();
  config.budget_steps = 1;
  TrainingSet set = TrainingSet::split(data);
  set.train_weights = variedWeights(set, 1.0);
  set.train_weights[3] = 0.0;
  const std::string id = data.samples[set.train_indices[3]].id.str();
  try {
    train(set, config);
    ADD_FAILURE() << "a weight of 0 trained";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(id), std::string::npos) << error.what();
  }
  set.train_weights[3] = NAN;
  EXPECT_THROW(train(set, config), std::invalid_argument);
  set.train_weights.pop_back();  // one weight too few
  EXPECT_THROW(train(set, config), std::invalid_argument);

  // The file form (ftncfm_train --sample-weights): the first bad or missing id is named.
  auto fileError = [&](const std::string& text) -> std::string {
    std::ofstream(path("weights.json")) << text;
    try {
      sampleWeightsFromFile(path("weights.json"), data, set.train_indices);
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "";
  };
  nlohmann::json weights = nlohmann::json::object();
  for (size_t index : set.train_indices) weights[data.samples[index].id.str()] = 0.5;
  EXPECT_EQ(fileError(weights.dump()), "");
  EXPECT_EQ(sampleWeightsFromFile(path("weights.json"), data, set.train_indices),
            std::vector<double>(set.train_indices.size(), 0.5));
  const std::vector<nlohmann::json> bad_weights = {0, -1.0, nullptr, "1"};
  for (const nlohmann::json& bad : bad_weights) {
    nlohmann::json file = weights;
    file[id] = bad;
    const std::string error = fileError(file.dump());
    EXPECT_NE(error.find(path("weights.json")), std::string::npos) << error;
    EXPECT_NE(error.find(id), std::string::npos) << error;
  }
  nlohmann::json missing = weights;
  missing.erase(id);
  EXPECT_NE(fileError(missing.dump()).find("no weight for training sample " + id),
            std::string::npos);
  EXPECT_NE(fileError("[1, 2]").find("not a JSON object"), std::string::npos);
  EXPECT_NE(fileError("{").find("not JSON"), std::string::npos);
}

// The weights are among a state's recorded inputs: a resume with other weights (or none) is
// refused, one with the same weights continues.
TEST_F(TrainingTest, AResumeChecksTheSampleWeights) {
  const Dataset data = test::tinyDataset(4, 6, 1);
  auto config = tinyConfig();
  config.budget_steps = 2;
  config.checkpoint_path = path("state.ckpt");
  TrainingSet set = TrainingSet::split(data);
  set.train_weights = variedWeights(set, 1.0);
  train(set, config);

  auto resume = tinyConfig();
  resume.budget_steps = 4;
  resume.resume_from = path("state.ckpt");
  EXPECT_EQ(resumeError(set, resume), "");
  TrainingSet other = set;
  other.train_weights = variedWeights(set, 2.0);
  EXPECT_NE(resumeError(other, resume).find("it was trained with sample weights"),
            std::string::npos)
      << resumeError(other, resume);
  other.train_weights.clear();
  EXPECT_NE(resumeError(other, resume).find("this run has none"), std::string::npos)
      << resumeError(other, resume);
}

// Checked before any data is loaded (ftncfm_train exits 2): a rate that is not finite, an
// architecture that cannot be built, a guide fraction that is not a number.
TEST_F(TrainingTest, BadNumbersAndArchitecturesAreRefusedByValidate) {
  auto config = tinyConfig();
  EXPECT_NO_THROW(config.validate());
  config.learning_rate = std::numeric_limits<double>::infinity();
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = tinyConfig();
  config.weight_decay = NAN;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = tinyConfig();
  config.model.dropout = NAN;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = tinyConfig();
  config.model.heads = 3;  // d_model 32
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = tinyConfig();
  config.model.image_encoder = "bogus";
  EXPECT_THROW(config.validate(), std::invalid_argument);
  EXPECT_THROW(guideBudgetSteps(100, NAN), std::invalid_argument);
  EXPECT_THROW(guideBudgetSteps(100, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}

}  // namespace
}  // namespace ftncfm::models
