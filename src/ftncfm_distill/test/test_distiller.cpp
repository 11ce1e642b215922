// The distillation loop (issue 12: budgets and init, pixel range, frozen network, per-task
// minibatches, the two-mode toy, bit-exact resume, cancel, plateau, nearest real samples).
#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <thread>

#include "ftncfm_distill/distill_checkpoint.h"
#include "ftncfm_distill/distiller.h"

namespace ftncfm {
namespace distill {
namespace {

// h = [flatten(images) W ; states ; actions] with a fixed projection W (a parameter the distiller
// must freeze); counts the rows it is asked for.
class ToyFeatures : public FeatureNetwork {
 public:
  ToyFeatures(int64_t pixels, int64_t projected, int64_t state_dim, int64_t action_dim)
      : state_dim_(state_dim), action_dim_(action_dim) {
    weight_ = projected > 0 ? at::randn({pixels, projected}, at::detail::createCPUGenerator(99))
                                  .div_(std::sqrt(static_cast<double>(pixels)))
                                  .requires_grad_(true)
                            : at::Tensor();
    image_dim_ = projected > 0 ? projected : pixels;
  }
  int64_t featureDim() const override { return image_dim_ + state_dim_ + action_dim_; }
  at::Tensor features(const at::Tensor& images, const at::Tensor& states, const at::Tensor& actions,
                      int64_t /*task*/) override {
    rows_seen += images.size(0);
    at::Tensor image_part = images.flatten(1);
    if (weight_.defined()) image_part = image_part.matmul(weight_);
    return at::cat({image_part, states, actions}, 1);
  }
  std::vector<at::Tensor> parameters() const override {
    return weight_.defined() ? std::vector<at::Tensor>{weight_} : std::vector<at::Tensor>{};
  }
  const at::Tensor& weight() const { return weight_; }
  int64_t rows_seen = 0;

 private:
  int64_t state_dim_;
  int64_t action_dim_;
  int64_t image_dim_ = 0;
  at::Tensor weight_;
};

std::string scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ftncfm_distiller_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

RealTaskData randomTask(int64_t task_index, int64_t n, uint64_t seed, bool uint8_images = false) {
  at::Generator g = at::detail::createCPUGenerator(seed);
  RealTaskData task;
  task.task_index = task_index;
  task.task = "task" + std::to_string(task_index);
  task.instruction = "do task " + std::to_string(task_index);
  const at::Tensor images = at::rand({n, 3, 4, 4}, g);
  task.images = uint8_images ? (images * 255).round().to(at::kByte) : images;
  task.states = at::randn({n, 3}, g);
  task.actions = at::randn({n, 2}, g);
  task.probabilities = at::rand({n}, g) + 0.05;
  for (int64_t i = 0; i < n; ++i) {
    task.ids.push_back("bag" + std::to_string(task_index) + "/0/" + std::to_string(i));
  }
  return task;
}

DistillParams smallParams() {
  DistillParams params;
  params.ratio = 0.1;
  params.seed = 5;
  params.max_iterations = 12;
  params.plateau_window = 0;
  params.synthetic_batch = 3;
  params.psi.frequencies = 32;
  params.synthetic_lr = 0.05;
  params.psi_lr = 0.05;
  return params;
}

TEST(Distiller, BudgetsAndInitFromRealSamplesDrawnByP) {
  ToyFeatures network(48, 4, 3, 2);
  std::vector<RealTaskData> tasks = {randomTask(0, 60, 1), randomTask(3, 20, 2, true)};
  tasks[0].probabilities.narrow(0, 0, 30).zero_();  // the first half never drawn
  Distiller distiller(network, tasks, smallParams());
  EXPECT_EQ(distiller.budgets(), (std::vector<int64_t>{6, 2}));
  const auto& synthetic = distiller.synthetic();
  ASSERT_EQ(synthetic.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const SyntheticTask& task = synthetic[k];
    EXPECT_EQ(task.task_index, tasks[k].task_index);
    EXPECT_EQ(task.instruction, tasks[k].instruction);
    EXPECT_EQ(task.size(), distiller.budgets()[k]);
    EXPECT_TRUE(task.images.is_contiguous());
    EXPECT_EQ(task.images.scalar_type(), at::kFloat);
    ASSERT_EQ(static_cast<int64_t>(task.init_rows.size()), task.size());
    std::set<int64_t> distinct(task.init_rows.begin(), task.init_rows.end());
    EXPECT_EQ(static_cast<int64_t>(distinct.size()), task.size());  // without replacement
    for (int64_t i = 0; i < task.size(); ++i) {
      const int64_t row = task.init_rows[i];
      if (k == 0) {
        EXPECT_GE(row, 30);
      }
      const at::Tensor real_image =
          k == 1 ? tasks[k].images[row].to(at::kFloat) / 255.0 : tasks[k].images[row];
      EXPECT_TRUE(at::equal(task.images[i].detach(), real_image));
      EXPECT_TRUE(at::equal(task.states[i].detach(), tasks[k].states[row]));
      EXPECT_TRUE(at::equal(task.actions[i].detach(), tasks[k].actions[row]));
    }
  }
  // Before any step, each synthetic sample's nearest real sample is the one it was copied from.
  const std::vector<DistilledTask> distilled = distiller.distilledTasks();
  for (size_t k = 0; k < 2; ++k) {
    for (size_t i = 0; i < distilled[k].nearest_rows.size(); ++i) {
      EXPECT_EQ(distilled[k].nearest_rows[i], synthetic[k].init_rows[i]);
      EXPECT_EQ(distilled[k].nearest_ids[i], tasks[k].ids[synthetic[k].init_rows[i]]);
      EXPECT_NEAR(distilled[k].nearest_distances[i], 0.0, 1e-3);
    }
  }
}

TEST(Distiller, GaussianInitStaysInRange) {
  ToyFeatures network(48, 4, 3, 2);
  DistillParams params = smallParams();
  params.init = SyntheticInit::kGaussian;
  params.init_noise_std = 1.0;
  Distiller distiller(network, {randomTask(0, 50, 3)}, params);
  const SyntheticTask& task = distiller.synthetic()[0];
  EXPECT_EQ(task.size(), 5);
  EXPECT_TRUE(task.init_rows.empty());
  EXPECT_GE(task.images.min().item<double>(), 0.0);
  EXPECT_LE(task.images.max().item<double>(), 1.0);
  EXPECT_EQ(task.states.sizes(), (at::IntArrayRef{5, 3}));
}

TEST(Distiller, PixelsStayInRangeAndTheNetworkStaysFrozen) {
  ToyFeatures network(48, 4, 3, 2);
  DistillParams params = smallParams();
  params.synthetic_lr = 0.5;  // large steps push pixels against both bounds
  params.max_iterations = 15;
  Distiller distiller(network, {randomTask(0, 80, 4)}, params);
  const at::Tensor weight_before = network.weight().detach().clone();
  const at::Tensor images_before = distiller.synthetic()[0].images.detach().clone();
  const DistillResult result = distiller.run();
  EXPECT_EQ(result.status, DistillStatus::kIterationCap);
  EXPECT_EQ(result.iterations, 15);
  const at::Tensor images = distiller.synthetic()[0].images.detach();
  EXPECT_GE(images.min().item<double>(), 0.0);
  EXPECT_LE(images.max().item<double>(), 1.0);
  EXPECT_GT(images.eq(0.0).sum().item<int64_t>() + images.eq(1.0).sum().item<int64_t>(), 0);
  EXPECT_FALSE(at::equal(images, images_before));  // gradients reached the synthetic images
  EXPECT_FALSE(network.weight().requires_grad());
  EXPECT_FALSE(network.weight().grad().defined());
  EXPECT_TRUE(at::equal(network.weight(), weight_before));
  ASSERT_EQ(result.tasks.size(), 1u);
  EXPECT_TRUE(at::equal(result.tasks[0].synthetic.images, images));
  EXPECT_FALSE(result.tasks[0].synthetic.images.requires_grad());
}

TEST(Distiller, EachIterationSeesAndStepsOnlyASyntheticMinibatchPerTask) {
  ToyFeatures network(48, 4, 3, 2);
  DistillParams params = smallParams();
  params.ratio = 0.5;  // budgets 40 and 10
  params.synthetic_batch = 4;
  Distiller distiller(network, {randomTask(0, 80, 5), randomTask(1, 20, 6)}, params);
  distiller.realFeatures(0);  // the real features are computed once, here
  const int64_t before = network.rows_seen;
  for (int step = 1; step <= 3; ++step) {
    std::vector<at::Tensor> states_before;
    for (const SyntheticTask& task : distiller.synthetic()) {
      states_before.push_back(task.states.clone());
    }
    distiller.step();
    EXPECT_EQ(network.rows_seen - before, 8 * step);
    for (size_t k = 0; k < 2; ++k) {
      // Exactly the minibatch's rows moved (row-wise AdamW: no drift of the others).
      const at::Tensor moved = (distiller.synthetic()[k].states != states_before[k]).any(1).sum();
      EXPECT_EQ(moved.item<int64_t>(), 4) << "task " << k << " step " << step;
    }
  }
}

// Real features from two clusters; p puts ~all mass on one; the synthetic set starts from
// Gaussian noise around the task's overall mean, so only p can pick the side.
double syntheticModeBias(bool weight_on_low_mode) {
  const int64_t n = 40;
  at::Generator g = at::detail::createCPUGenerator(21);
  RealTaskData task;
  task.task = "two_modes";
  task.images = at::empty({n, 3, 2, 2});
  task.states = at::empty({n, 2});
  task.actions = at::empty({n, 1});
  task.probabilities = at::empty({n});
  for (int64_t i = 0; i < n; ++i) {
    const bool low = i < n / 2;
    task.images[i] = (low ? 0.2 : 0.8) + 0.02 * at::randn({3, 2, 2}, g);
    task.states[i] = (low ? -1.0 : 1.0) + 0.05 * at::randn({2}, g);
    task.actions[i] = low ? -0.5 : 0.5;
    task.probabilities[i] = low == weight_on_low_mode ? 1.0 : 0.001;
    task.ids.push_back("two_modes/0/" + std::to_string(i));
  }
  task.images.clamp_(0.0, 1.0);
  ToyFeatures network(12, 0, 2, 1);
  DistillParams params;
  params.ratio = 0.1;
  params.seed = 3;
  params.init = SyntheticInit::kGaussian;
  params.init_noise_std = 0.05;
  params.max_iterations = 200;
  params.plateau_window = 0;
  params.psi.frequencies = 64;
  params.synthetic_lr = 0.02;
  params.synthetic_schedule.kind = LrSchedule::kConstant;
  const DistillResult result = distill(network, {task}, params);
  // Mean over the synthetic samples of the state (the clusters sit at -1 and +1) and the image.
  const SyntheticTask& synthetic = result.tasks[0].synthetic;
  EXPECT_EQ(synthetic.size(), 4);
  const double state = synthetic.states.mean().item<double>();
  const double image = synthetic.images.mean().item<double>() - 0.5;
  // Every synthetic sample's nearest real sample lies in the weighted cluster.
  for (int64_t row : result.tasks[0].nearest_rows) EXPECT_EQ(row < n / 2, weight_on_low_mode);
  return state + image;
}

TEST(Distiller, OnATwoModeToyTheWeightsDecideTheMode) {
  EXPECT_LT(syntheticModeBias(/*weight_on_low_mode=*/true), -0.5);
  EXPECT_GT(syntheticModeBias(/*weight_on_low_mode=*/false), 0.5);
}

void expectSameState(Distiller& a, Distiller& b) {
  ASSERT_EQ(a.iteration(), b.iteration());
  for (size_t k = 0; k < a.synthetic().size(); ++k) {
    EXPECT_TRUE(at::equal(a.synthetic()[k].images, b.synthetic()[k].images)) << "task " << k;
    EXPECT_TRUE(at::equal(a.synthetic()[k].states, b.synthetic()[k].states)) << "task " << k;
    EXPECT_TRUE(at::equal(a.synthetic()[k].actions, b.synthetic()[k].actions)) << "task " << k;
  }
  const auto state_a = a.psi().namedState();
  const auto state_b = b.psi().namedState();
  ASSERT_EQ(state_a.size(), state_b.size());
  for (size_t i = 0; i < state_a.size(); ++i) {
    EXPECT_TRUE(at::equal(state_a[i].second, state_b[i].second)) << state_a[i].first;
  }
}

void resumeIsBitExact(DistillParams params, const std::string& name) {
  const std::string dir = scratchDir(name);
  auto tasks = [] { return std::vector<RealTaskData>{randomTask(0, 60, 7), randomTask(1, 30, 8)}; };
  params.max_iterations = 14;

  ToyFeatures network_a(48, 4, 3, 2);
  Distiller uninterrupted(network_a, tasks(), params);
  const DistillResult expected = uninterrupted.run();
  EXPECT_EQ(expected.iterations, 14);

  // Interrupted at iteration 9 (the periodic checkpoint is at 5; cancel writes 9).
  params.checkpoint_path = dir + "/run.ckpt";
  params.checkpoint_every = 5;
  {
    ToyFeatures network_b(48, 4, 3, 2);
    Distiller first(network_b, tasks(), params);
    DistillCallbacks callbacks;
    callbacks.cancelled = [&first] { return first.iteration() >= 9; };
    const DistillResult cancelled = first.run(callbacks);
    EXPECT_EQ(cancelled.status, DistillStatus::kCancelled);
    EXPECT_EQ(cancelled.iterations, 9);
  }
  ToyFeatures network_c(48, 4, 3, 2);
  Distiller resumed(network_c, tasks(), params);
  const DistillResult result = resumed.run();
  EXPECT_TRUE(result.resumed);
  EXPECT_EQ(result.iterations, 14);
  EXPECT_EQ(result.final_loss, expected.final_loss);  // bitwise
  expectSameState(uninterrupted, resumed);
  for (size_t k = 0; k < result.tasks.size(); ++k) {
    EXPECT_EQ(result.tasks[k].nearest_ids, expected.tasks[k].nearest_ids);
  }
  // One more step of each (optimizer moments and schedules were restored too).
  uninterrupted.step();
  resumed.step();
  expectSameState(uninterrupted, resumed);
  std::filesystem::remove_all(dir);
}

TEST(Distiller, ResumedRunEqualsUninterruptedBitwise) {
  resumeIsBitExact(smallParams(), "resume_layernorm");
}

TEST(Distiller, ResumedRunEqualsUninterruptedBitwiseWithBatchNormSampledAndStepSchedule) {
  DistillParams params = smallParams();
  params.psi.norm = PsiNorm::kBatchNorm;
  params.real_side = RealSide::kSampled;
  params.real_batch = 16;
  params.synthetic_schedule.kind = LrSchedule::kStep;
  params.synthetic_schedule.step_size = 4;
  params.psi_schedule.kind = LrSchedule::kConstant;
  params.synthetic_weight_decay = 0.01;
  params.plateau_window = 3;
  params.plateau_patience = 100;
  resumeIsBitExact(params, "resume_batchnorm");
}

TEST(Distiller, CancelStopsPromptlyAndLeavesAValidCheckpoint) {
  const std::string dir = scratchDir("cancel");
  DistillParams params = smallParams();
  params.max_iterations = 1000000;
  params.checkpoint_path = dir + "/run.ckpt";
  params.checkpoint_every = 4;
  ToyFeatures network(48, 4, 3, 2);

  // Cancel before the first iteration: nothing done, nothing written.
  {
    Distiller distiller(network, {randomTask(0, 40, 9)}, params);
    DistillCallbacks callbacks;
    callbacks.cancelled = [] { return true; };
    const DistillResult result = distiller.run(callbacks);
    EXPECT_EQ(result.status, DistillStatus::kCancelled);
    EXPECT_EQ(result.iterations, 0);
    EXPECT_FALSE(std::filesystem::exists(params.checkpoint_path));
  }
  // Cancel from another thread while the run is going.
  std::atomic<bool> cancel{false};
  std::atomic<int64_t> last_iteration{0};
  Distiller distiller(network, {randomTask(0, 40, 9)}, params);
  DistillCallbacks callbacks;
  callbacks.cancelled = [&cancel] { return cancel.load(); };
  callbacks.progress = [&](const DistillProgress& progress) {
    EXPECT_EQ(progress.iteration, last_iteration.load() + 1);  // monotone, one at a time
    EXPECT_GE(progress.eta_seconds, 0.0);
    EXPECT_EQ(progress.max_iterations, 1000000);
    ASSERT_EQ(progress.task_losses.size(), 1u);
    EXPECT_NEAR(progress.task_losses[0], progress.loss, 1e-7);
    EXPECT_GT(progress.frequency_norm_mean, 0.0);
    EXPECT_GT(progress.synthetic_lr, 0.0);
    EXPECT_GT(progress.psi_lr, 0.0);
    last_iteration = progress.iteration;
  };
  std::chrono::steady_clock::time_point cancelled_at;
  std::atomic<bool> returned{false};  // a run that ends early must not leave the canceller waiting
  std::thread canceller([&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (last_iteration.load() < 6 && !returned.load() &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    cancelled_at = std::chrono::steady_clock::now();
    cancel = true;
  });
  const DistillResult result = distiller.run(callbacks);
  const auto returned_at = std::chrono::steady_clock::now();
  returned = true;
  canceller.join();
  ASSERT_GE(last_iteration.load(), 6) << "the run ended or stalled before it could be cancelled";
  EXPECT_EQ(result.status, DistillStatus::kCancelled);
  EXPECT_LT(std::chrono::duration<double>(returned_at - cancelled_at).count(), 2.0);
  EXPECT_LT(result.iterations, 100);
  EXPECT_TRUE(result.tasks[0].nearest_ids.empty());  // no coreset from a cancelled run

  // The checkpoint holds the last whole iteration and resumes.
  ToyFeatures other_network(48, 4, 3, 2);
  Distiller reloaded(other_network, {randomTask(0, 40, 9)}, params);
  reloaded.loadCheckpoint(params.checkpoint_path);
  EXPECT_EQ(reloaded.iteration(), result.iterations);
  expectSameState(distiller, reloaded);
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename(), "run.ckpt");  // no temporary left behind
    ++files;
  }
  EXPECT_EQ(files, 1u);
  std::filesystem::remove_all(dir);
}

TEST(Distiller, ACheckpointOfOtherParametersOrDataIsRefused) {
  const std::string dir = scratchDir("refuse");
  ToyFeatures network(48, 4, 3, 2);
  DistillParams params = smallParams();
  Distiller distiller(network, {randomTask(0, 40, 10)}, params);
  distiller.step();
  distiller.saveCheckpoint(dir + "/run.ckpt");
  DistillParams other = params;
  other.seed = 6;
  Distiller wrong_params(network, {randomTask(0, 40, 10)}, other);
  EXPECT_THROW(wrong_params.loadCheckpoint(dir + "/run.ckpt"), std::runtime_error);
  Distiller wrong_data(network, {randomTask(0, 40, 11)}, params);
  EXPECT_THROW(wrong_data.loadCheckpoint(dir + "/run.ckpt"), std::runtime_error);
  Distiller right(network, {randomTask(0, 40, 10)}, params);
  right.loadCheckpoint(dir + "/run.ckpt");
  expectSameState(distiller, right);
  std::filesystem::remove_all(dir);
}

// Issue 15: the same ids, p and shapes are not enough: a checkpoint of another feature network
// (another guide) or of other sample contents (the same ids ingested anew) is refused too; one
// written before these checks existed (no "network"/"contents" in its header) resumes as before.
TEST(Distiller, ACheckpointOfAnotherNetworkOrOtherContentsIsRefused) {
  const std::string dir = scratchDir("refuse_inputs");
  ToyFeatures network(48, 4, 3, 2);
  const DistillParams params = smallParams();
  Distiller distiller(network, {randomTask(0, 40, 10)}, params);
  distiller.step();
  distiller.saveCheckpoint(dir + "/run.ckpt");
  const auto loadError = [&](FeatureNetwork& net, RealTaskData task) {
    Distiller other(net, {std::move(task)}, params);
    try {
      other.loadCheckpoint(dir + "/run.ckpt");
    } catch (const std::runtime_error& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  ToyFeatures another(48, 4, 3, 2);
  {
    at::NoGradGuard no_grad;
    another.weight().add_(0.5);
  }
  EXPECT_NE(loadError(another, randomTask(0, 40, 10)).find("another feature network"),
            std::string::npos);
  RealTaskData redrawn = randomTask(0, 40, 10);
  redrawn.images.select(0, 0).fill_(0.25);
  EXPECT_NE(loadError(network, redrawn).find("images, states or actions"), std::string::npos);
  EXPECT_EQ(loadError(network, randomTask(0, 40, 10)), "");

  DistillCheckpoint old = readDistillCheckpoint(dir + "/run.ckpt");
  nlohmann::json header = nlohmann::json::parse(old.header);
  header.erase("network");
  header.erase("contents");
  old.header = header.dump();
  writeDistillCheckpoint(dir + "/run.ckpt", old);
  EXPECT_EQ(loadError(another, randomTask(0, 40, 10)), "");
  std::filesystem::remove_all(dir);
}

// ToyFeatures plus one column for the instruction (its length), so two phrasings of a task give
// different h; records the instructions of every synthetic call with per-row texts.
class PhrasedToyFeatures : public ToyFeatures {
 public:
  PhrasedToyFeatures() : ToyFeatures(48, 4, 3, 2) {}
  int64_t featureDim() const override { return ToyFeatures::featureDim() + 1; }
  at::Tensor features(const at::Tensor& images, const at::Tensor& states, const at::Tensor& actions,
                      int64_t task) override {
    return withText(images, states, actions, task,
                    std::vector<std::string>(static_cast<size_t>(images.size(0)),
                                             "do task " + std::to_string(task)));
  }
  at::Tensor featuresWithInstructions(const at::Tensor& images, const at::Tensor& states,
                                      const at::Tensor& actions, int64_t task,
                                      const std::vector<std::string>& instructions) override {
    seen.push_back(instructions);
    return withText(images, states, actions, task, instructions);
  }
  std::vector<std::vector<std::string>> seen;

 private:
  at::Tensor withText(const at::Tensor& images, const at::Tensor& states, const at::Tensor& actions,
                      int64_t task, const std::vector<std::string>& texts) {
    std::vector<float> lengths;
    for (const std::string& text : texts) lengths.push_back(static_cast<float>(text.size()));
    const at::Tensor column =
        at::tensor(lengths, at::kFloat).reshape({-1, 1}).div(10.0).to(images.device());
    return at::cat({ToyFeatures::features(images, states, actions, task), column}, 1);
  }
};

// Lab log entry 16: a task is recorded in several phrasings and the real side is encoded with each
// row's own, so a synthetic sample started from a row must be encoded with that row's phrasing
// too; with the task's one phrasing it would start away from its init in feature space (and the
// synthesis would spend its steps on the difference). Its nearest real sample is then its init
// at distance 0, every iteration's minibatch is encoded with the inits' phrasings, and a
// checkpoint of other phrasings (or from before them) is refused.
TEST(Distiller, SyntheticSamplesAreEncodedWithTheirInitsPhrasing) {
  const std::string dir = scratchDir("phrasings");
  PhrasedToyFeatures network;
  const auto phrasedTask = [](const std::string& second) {
    RealTaskData task = randomTask(0, 20, 31);
    for (int64_t i = 0; i < task.size(); ++i) {
      task.row_instructions.push_back(i % 2 == 0 ? "put it there" : second);
    }
    return task;
  };
  const RealTaskData task = phrasedTask("place the thing over there now");
  DistillParams params = smallParams();
  params.ratio = 0.25;  // 5 samples, more than the synthetic batch of 3
  Distiller distiller(network, {task}, params);
  const SyntheticTask& synthetic = distiller.synthetic()[0];
  ASSERT_EQ(synthetic.size(), 5);
  const std::vector<std::string> texts = syntheticRowInstructions(synthetic, task);
  ASSERT_EQ(texts.size(), 5u);
  std::set<std::string> distinct(texts.begin(), texts.end());
  ASSERT_EQ(distinct.size(), 2u) << "the test needs both phrasings among the synthetic samples";
  for (size_t i = 0; i < texts.size(); ++i) {
    EXPECT_EQ(texts[i], task.row_instructions[static_cast<size_t>(synthetic.init_rows[i])]);
  }
  const std::vector<DistilledTask> before = distiller.distilledTasks();
  for (size_t i = 0; i < before[0].nearest_rows.size(); ++i) {
    EXPECT_EQ(before[0].nearest_rows[i], synthetic.init_rows[i]) << "sample " << i;
    EXPECT_NEAR(before[0].nearest_distances[i], 0.0, 1e-3) << "sample " << i;
  }
  network.seen.clear();
  distiller.step();
  // One call for the synthetic minibatch (the real side was encoded before), 3 rows, each with
  // the phrasing of one of the synthetic samples.
  ASSERT_EQ(network.seen.size(), 1u);
  EXPECT_EQ(network.seen[0].size(), 3u);
  for (const std::string& text : network.seen[0]) EXPECT_EQ(distinct.count(text), 1u) << text;

  distiller.saveCheckpoint(dir + "/run.ckpt");
  const auto loadError = [&](const RealTaskData& real) {
    Distiller other(network, {real}, params);
    try {
      other.loadCheckpoint(dir + "/run.ckpt");
    } catch (const std::runtime_error& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_EQ(loadError(task), "");
  EXPECT_NE(loadError(phrasedTask("another phrasing")).find("instructions differ"),
            std::string::npos);
  DistillCheckpoint old = readDistillCheckpoint(dir + "/run.ckpt");
  nlohmann::json header = nlohmann::json::parse(old.header);
  header.erase("phrasings");
  old.header = header.dump();
  writeDistillCheckpoint(dir + "/run.ckpt", old);
  EXPECT_NE(loadError(task).find("before synthetic samples were encoded"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Distiller, PrecomputedRealFeaturesAreUsedAsGiven) {
  ToyFeatures network(48, 4, 3, 2);
  std::vector<RealTaskData> computed = {randomTask(0, 40, 14)};
  std::vector<RealTaskData> given = {randomTask(0, 40, 14)};
  {
    at::NoGradGuard no_grad;
    given[0].features = 3.0 * network.features(given[0].images, given[0].states, given[0].actions,
                                               0);  // normalized by the loop
  }
  network.rows_seen = 0;
  Distiller a(network, computed, smallParams());
  EXPECT_EQ(a.realFeatures(0).size(0), 40);
  EXPECT_EQ(network.rows_seen, 40);
  Distiller b(network, given, smallParams());
  EXPECT_EQ(b.realFeatures(0).size(0), 40);
  EXPECT_EQ(network.rows_seen, 40);  // not recomputed
  EXPECT_TRUE(at::allclose(a.realFeatures(0), b.realFeatures(0), 1e-5, 1e-6));
  EXPECT_NEAR(a.step(), b.step(), 1e-5);
}

TEST(Distiller, PlateauRuleStopsTheRun) {
  ToyFeatures network(48, 4, 3, 2);
  DistillParams params = smallParams();
  params.max_iterations = 100;
  params.plateau_window = 2;
  params.plateau_patience = 1;
  params.plateau_min_improvement = 0.99;  // nothing counts as an improvement after the first
  const DistillResult result = distill(network, {randomTask(0, 40, 12)}, params);
  EXPECT_EQ(result.status, DistillStatus::kPlateau);
  EXPECT_EQ(result.iterations, 4);
}

TEST(Distiller, BadInputsAreRejectedWithTheReason) {
  ToyFeatures network(48, 4, 3, 2);
  RealTaskData task = randomTask(0, 10, 13);
  task.images[0][0][0][0] = 1.5;
  EXPECT_THROW(Distiller(network, {task}, smallParams()), std::invalid_argument);
  task = randomTask(0, 10, 13);
  task.probabilities.zero_();
  EXPECT_THROW(Distiller(network, {task}, smallParams()), std::invalid_argument);
  task = randomTask(0, 10, 13);
  task.ids.pop_back();
  EXPECT_THROW(Distiller(network, {task}, smallParams()), std::invalid_argument);
  DistillParams params = smallParams();
  params.ratio = 0.0;
  EXPECT_THROW(Distiller(network, {randomTask(0, 10, 13)}, params), std::invalid_argument);
  EXPECT_THROW(Distiller(network, {}, smallParams()), std::invalid_argument);
}

// standardized_lr: a state dimension whose real spread is 1000x smaller moves 1000x less, so it
// stays inside the data (the benchmark's finger openings drifted 3-4x past the recorded range
// with one raw-unit rate for every dimension).
TEST(Distiller, StandardizedLrMovesEachDimensionInItsOwnUnits) {
  ToyFeatures network(48, 4, 3, 2);
  RealTaskData task = randomTask(0, 60, 1);
  task.states.select(1, 2).mul_(1e-3);
  task.actions.select(1, 1).mul_(1e-3);
  const auto drift = [&](bool standardized) {
    DistillParams params = smallParams();
    params.standardized_lr = standardized;
    params.max_iterations = 20;
    Distiller distiller(network, {task}, params);
    const at::Tensor states0 = distiller.synthetic()[0].states.detach().clone();
    const at::Tensor actions0 = distiller.synthetic()[0].actions.detach().clone();
    distiller.run();
    return std::make_pair((distiller.synthetic()[0].states - states0).abs().amax(0),
                          (distiller.synthetic()[0].actions - actions0).abs().amax(0));
  };
  const auto [states_std, actions_std] = drift(true);
  const auto [states_raw, actions_raw] = drift(false);
  // An AdamW step is at most about lr x scale: 20 steps of 0.05 x 1e-3 at most ~1e-3.
  const double bound = 20 * 0.05 * 1e-3 * 1.5;
  EXPECT_LT(states_std[2].item<double>(), bound);
  EXPECT_LT(actions_std[1].item<double>(), bound);
  EXPECT_GT(states_std[0].item<double>(), 10 * bound);  // the unit-spread dimensions do move
  // Raw units: the small dimension moves like the others, far outside its spread.
  EXPECT_GT(states_raw[2].item<double>(), 10 * bound);
  EXPECT_GT(actions_raw[1].item<double>(), 10 * bound);
}

// synthesize: a part left out keeps its init row's values bit for bit (the expert's labels when
// actions is off) while the others still move; nothing synthesized at all is refused.
TEST(Distiller, APartLeftOutOfTheSynthesisKeepsItsInitValues) {
  ToyFeatures network(48, 4, 3, 2);
  const RealTaskData task = randomTask(0, 60, 2);
  DistillParams params = smallParams();
  params.synthesize.states = false;
  params.synthesize.actions = false;
  Distiller distiller(network, {task}, params);
  const at::Tensor images0 = distiller.synthetic()[0].images.detach().clone();
  distiller.run();
  const SyntheticTask& synthetic = distiller.synthetic()[0];
  const at::Tensor rows = at::tensor(synthetic.init_rows, at::kLong);
  EXPECT_TRUE(at::equal(synthetic.states, task.states.index_select(0, rows)));
  EXPECT_TRUE(at::equal(synthetic.actions, task.actions.index_select(0, rows)));
  EXPECT_FALSE(at::equal(synthetic.images, images0));  // the images were still synthesized

  params = smallParams();
  params.synthesize.images = false;
  Distiller images_kept(network, {task}, params);
  images_kept.run();
  const SyntheticTask& kept = images_kept.synthetic()[0];
  const at::Tensor kept_rows = at::tensor(kept.init_rows, at::kLong);
  EXPECT_TRUE(at::equal(kept.images, task.images.index_select(0, kept_rows)));
  EXPECT_FALSE(at::equal(kept.actions, task.actions.index_select(0, kept_rows)));

  params.synthesize = {false, false, false};
  EXPECT_THROW(Distiller(network, {task}, params), std::invalid_argument);
}

}  // namespace
}  // namespace distill
}  // namespace ftncfm
