#include "ftncfm_models/training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "checkpoint_file.h"
#include "ftncfm_core/checksum.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/job_files.h"
#include "ftncfm_core/malloc_tuning.h"
#include "ftncfm_models/policy_net.h"
#include "policy_model_io.h"

namespace ftncfm::models {
namespace {

namespace F = torch::nn::functional;
using Clock = std::chrono::steady_clock;

constexpr char kStateKind[] = "training_state";
// Seeds derived from TrainingConfig::seed, decorrelated from the weight initialization's.
constexpr uint64_t kDataOrderStream = 0x9e3779b97f4a7c15ull;
constexpr uint64_t kDropoutStream = 0xd1b54a32d192ed03ull;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Everything besides the weights and AdamW that a resumed run needs to continue identically.
struct LoopState {
  int64_t step = 0;
  std::mt19937_64 rng;        // data order and augmentation
  std::vector<size_t> order;  // positions into train_indices, the current epoch's order
  size_t cursor = 0;          // next position in `order`
  double reference_val = std::numeric_limits<double>::infinity();  // convergence reference
  int evals_without_improvement = 0;
  double best_val = std::numeric_limits<double>::quiet_NaN();
  double last_val = std::numeric_limits<double>::quiet_NaN();
  double elapsed_seconds = 0.0;  // of earlier runs
  std::vector<TrainingProgress> evaluations;
  double learning_rate = 0.0;           // the current one (after decays)
  std::vector<int64_t> lr_decay_steps;  // one per decay done
  // restore_best: the weights (weightsBlob) of the best evaluation so far and its step.
  std::string best_weights;
  int64_t best_step = 0;
};

nlohmann::json progressJson(const TrainingProgress& p) {
  return {{"step", p.step},
          {"train_loss", p.train_loss},
          {"val_loss", p.val_loss},
          {"elapsed_seconds", p.elapsed_seconds}};
}

TrainingProgress progressFromJson(const nlohmann::json& j) {
  TrainingProgress p;
  p.step = j.at("step").get<int64_t>();
  // NaN is written as null by nlohmann::json.
  p.train_loss = j.at("train_loss").is_null() ? NAN : j.at("train_loss").get<double>();
  p.val_loss = j.at("val_loss").is_null() ? NAN : j.at("val_loss").get<double>();
  p.elapsed_seconds = j.at("elapsed_seconds").get<double>();
  return p;
}

double numberOrNan(const nlohmann::json& j) { return j.is_null() ? NAN : j.get<double>(); }

std::string indicesHash(const std::vector<size_t>& indices) {
  std::vector<uint64_t> values(indices.begin(), indices.end());
  return hex64(
      fnv1a64(reinterpret_cast<const uint8_t*>(values.data()), values.size() * sizeof(uint64_t)));
}

// What a training state must have been written on to be resumed: the data sets' ids (the cache
// checksum, datasetId) and which of their samples train and validate.
nlohmann::json inputsJson(const TrainingSet& set) {
  const std::string train_id = datasetId(*set.train_data);
  const std::string validation_id = set.validation_data == nullptr ? ""
                                    : set.validation_data == set.train_data
                                        ? train_id
                                        : datasetId(*set.validation_data);
  nlohmann::json inputs = {{"train_data", train_id},
                           {"train_indices", indicesHash(set.train_indices)},
                           {"validation_data", validation_id},
                           {"validation_indices", indicesHash(set.validation_indices)}};
  // Only when weighted, so an unweighted run's inputs (and older states) stay as they were.
  if (!set.train_weights.empty()) {
    inputs["train_weights"] =
        hex64(fnv1a64(reinterpret_cast<const uint8_t*>(set.train_weights.data()),
                      set.train_weights.size() * sizeof(double)));
  }
  return inputs;
}

void saveTrainingState(const std::string& path, const TrainingConfig& config,
                       const TrainingSet& set, const nlohmann::json& inputs,
                       const PolicyModel& model, const torch::optim::AdamW& optimizer,
                       const LoopState& loop, double elapsed_seconds) {
  std::ostringstream rng;
  rng << loop.rng;
  nlohmann::json evaluations = nlohmann::json::array();
  for (const auto& e : loop.evaluations) evaluations.push_back(progressJson(e));
  nlohmann::json header = {
      {"model", modelHeader(model)},
      {"training",
       {{"step", loop.step},
        {"seed", config.seed},
        {"batch_size", config.batch_size},
        {"learning_rate", config.learning_rate},
        {"weight_decay", config.weight_decay},
        {"augment_shift_pixels", config.augment_shift_pixels},
        {"restore_best", config.restore_best},
        {"best_step", loop.best_step},
        {"train_count", set.train_indices.size()},
        {"inputs", inputs},
        {"rng", rng.str()},
        {"order", loop.order},
        {"cursor", loop.cursor},
        {"reference_val",
         std::isinf(loop.reference_val) ? nlohmann::json() : nlohmann::json(loop.reference_val)},
        {"evals_without_improvement", loop.evals_without_improvement},
        {"best_val", loop.best_val},
        {"last_val", loop.last_val},
        {"elapsed_seconds", elapsed_seconds},
        {"current_learning_rate", loop.learning_rate},
        {"lr_decay_steps", loop.lr_decay_steps},
        {"lr_decays", config.lr_decays},
        {"lr_decay_factor", config.lr_decay_factor},
        {"lr_decay_latest_step", config.lr_decay_latest_step},
        {"evaluations", evaluations}}}};
  torch::serialize::OutputArchive archive;
  optimizer.save(archive);
  std::ostringstream optimizer_bytes;
  archive.save_to(optimizer_bytes);

  CheckpointFile file;
  file.kind = kStateKind;
  file.version = kTrainingStateVersion;
  file.header = header.dump();
  file.blobs["weights"] = weightsBlob(model);
  file.blobs["optimizer"] = optimizer_bytes.str();
  file.blobs["torch_generator"] = globalGeneratorState();
  if (!loop.best_weights.empty()) file.blobs["best_weights"] = loop.best_weights;
  writeCheckpointFile(path, file);
}

struct ResumedState {
  PolicyModel model;
  LoopState loop;
  std::string optimizer;
  std::string generator;
};

ResumedState loadTrainingState(const std::string& path, const TrainingConfig& config,
                               const TrainingSet& set, const nlohmann::json& inputs) {
  const CheckpointFile file = readCheckpointFile(path, kStateKind, kTrainingStateVersion);
  for (const char* blob : {"weights", "optimizer", "torch_generator"}) {
    if (file.blobs.count(blob) == 0) {
      throw std::runtime_error("training state '" + path + "' has no " + blob);
    }
  }
  nlohmann::json header;
  LoopState loop;
  try {
    header = nlohmann::json::parse(file.header);
    const auto& t = header.at("training");
    loop.step = t.at("step").get<int64_t>();
    std::istringstream rng(t.at("rng").get<std::string>());
    rng >> loop.rng;
    if (!rng) throw std::invalid_argument("unreadable rng state");
    t.at("order").get_to(loop.order);
    t.at("cursor").get_to(loop.cursor);
    loop.reference_val = t.at("reference_val").is_null() ? std::numeric_limits<double>::infinity()
                                                         : t.at("reference_val").get<double>();
    t.at("evals_without_improvement").get_to(loop.evals_without_improvement);
    loop.best_val = numberOrNan(t.at("best_val"));
    loop.last_val = numberOrNan(t.at("last_val"));
    loop.elapsed_seconds = t.at("elapsed_seconds").get<double>();
    for (const auto& e : t.at("evaluations")) loop.evaluations.push_back(progressFromJson(e));
    // States written before the decay existed: a constant learning rate.
    loop.learning_rate = t.value("current_learning_rate", config.learning_rate);
    loop.lr_decay_steps = t.value("lr_decay_steps", std::vector<int64_t>{});
    if (t.value("lr_decays", 0) != config.lr_decays ||
        t.value("lr_decay_factor", config.lr_decay_factor) != config.lr_decay_factor ||
        t.value("lr_decay_latest_step", int64_t{0}) != config.lr_decay_latest_step) {
      throw std::invalid_argument("it was trained with lr_decays " +
                                  std::to_string(t.value("lr_decays", 0)) +
                                  " (factor, latest step); the new run must use the same decay");
    }
    if (t.at("batch_size").get<int>() != config.batch_size) {
      throw std::invalid_argument("it was trained with batch_size " +
                                  std::to_string(t.at("batch_size").get<int>()) + ", not " +
                                  std::to_string(config.batch_size));
    }
    // These must match for the continuation to equal an uninterrupted run.
    if (t.at("learning_rate").get<double>() != config.learning_rate ||
        t.at("weight_decay").get<double>() != config.weight_decay ||
        t.at("augment_shift_pixels").get<int>() != config.augment_shift_pixels) {
      throw std::invalid_argument(
          "it was trained with learning_rate " +
          std::to_string(t.at("learning_rate").get<double>()) + ", weight_decay " +
          std::to_string(t.at("weight_decay").get<double>()) + ", augment_shift_pixels " +
          std::to_string(t.at("augment_shift_pixels").get<int>()) +
          "; the new run must use the same");
    }
    // The best weights are kept only when asked for: a state without them cannot restore.
    if (t.value("restore_best", false) != config.restore_best) {
      throw std::invalid_argument(std::string("it was trained with restore_best ") +
                                  (config.restore_best ? "off" : "on") +
                                  "; the new run must use the same");
    }
    loop.best_step = t.value("best_step", int64_t{0});
    if (t.at("seed").get<uint64_t>() != config.seed) {
      throw std::invalid_argument("it was trained with seed " +
                                  std::to_string(t.at("seed").get<uint64_t>()) + ", not " +
                                  std::to_string(config.seed));
    }
    // States written before the inputs were recorded: the sample count below is all there is.
    if (t.contains("inputs") && t.at("inputs") != inputs) {
      const auto& was = t.at("inputs");
      const std::string train = was.value("train_data", std::string());
      const std::string validation = was.value("validation_data", std::string());
      if (train == inputs.at("train_data") && validation == inputs.at("validation_data")) {
        if (was.value("train_indices", std::string()) == inputs.at("train_indices") &&
            was.value("validation_indices", std::string()) == inputs.at("validation_indices")) {
          // The same samples: what differs is the loss weights (a hash of them, or none).
          throw std::invalid_argument("it was trained with sample weights " +
                                      was.value("train_weights", std::string("none")) +
                                      ", this run has " +
                                      inputs.value("train_weights", std::string("none")));
        }
        throw std::invalid_argument(
            "it was trained on other train or validation samples of data set " + train);
      }
      throw std::invalid_argument("it was trained on data set " + train + " (validation " +
                                  validation + "), this run is on " +
                                  inputs.at("train_data").get<std::string>() + " (validation " +
                                  inputs.at("validation_data").get<std::string>() + ")");
    }
    if (t.at("train_count").get<size_t>() != set.train_indices.size() ||
        loop.order.size() != set.train_indices.size() || loop.cursor > loop.order.size()) {
      throw std::invalid_argument(
          "it was trained on " + std::to_string(t.at("train_count").get<size_t>()) +
          " samples, this training set has " + std::to_string(set.train_indices.size()));
    }
  } catch (const std::exception& error) {
    throw std::runtime_error("cannot resume from training state '" + path + "': " + error.what());
  }
  PolicyModel model = modelFromHeader(header.at("model"), file.blobs.at("weights"), path);
  auto requested = configJson(config.model), stored = configJson(model.config());
  for (const char* derived : {"state_dim", "action_dim", "vocabulary_size"}) {
    requested.erase(derived);
    stored.erase(derived);
  }
  if (requested != stored) {
    throw std::runtime_error("cannot resume from training state '" + path + "': its model config " +
                             stored.dump() + " differs from " + requested.dump());
  }
  if (file.blobs.count("best_weights")) loop.best_weights = file.blobs.at("best_weights");
  return {std::move(model), std::move(loop), file.blobs.at("optimizer"),
          file.blobs.at("torch_generator")};
}

// Shifts every image by its own random offset in [-shift, shift]^2, repeating edge pixels.
torch::Tensor shiftImages(const torch::Tensor& images, int shift, std::mt19937_64& rng) {
  const int64_t n = images.size(0), h = images.size(2), w = images.size(3);
  const auto padded =
      F::pad(images, F::PadFuncOptions({shift, shift, shift, shift}).mode(torch::kReplicate));
  std::uniform_int_distribution<int> offset(0, 2 * shift);
  std::vector<torch::Tensor> crops;
  crops.reserve(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const int dx = offset(rng), dy = offset(rng);
    crops.push_back(padded[i].narrow(1, dy, h).narrow(2, dx, w));
  }
  return torch::stack(crops);
}

double validationLoss(const PolicyModel& model, const TrainingSet& set) {
  if (set.validation_data == nullptr || set.validation_indices.empty()) return NAN;
  return model.loss(*set.validation_data, set.validation_indices);
}

void checkWeights(const TrainingSet& set) {
  if (set.train_weights.empty()) return;
  if (set.train_weights.size() != set.train_indices.size()) {
    throw std::invalid_argument("training set: " + std::to_string(set.train_weights.size()) +
                                " weights for " + std::to_string(set.train_indices.size()) +
                                " training samples");
  }
  for (size_t i = 0; i < set.train_weights.size(); ++i) {
    if (!(std::isfinite(set.train_weights[i]) && set.train_weights[i] > 0.0)) {
      throw std::invalid_argument(
          "training set: sample " + set.train_data->samples[set.train_indices[i]].id.str() +
          " has weight " + std::to_string(set.train_weights[i]) + ", not finite and > 0");
    }
  }
}

void checkIndices(const Dataset* data, const std::vector<size_t>& indices, const char* what) {
  if (data == nullptr) return;
  for (size_t index : indices) {
    if (index >= data->samples.size()) {
      throw std::invalid_argument(std::string("training set: ") + what + " index " +
                                  std::to_string(index) + " >= data set size " +
                                  std::to_string(data->samples.size()));
    }
  }
}

}  // namespace

void TrainingConfig::validate() const {
  auto require = [](bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument("TrainingConfig." + message);
  };
  require(threads > 0, "threads must be positive");
  require(learning_rate > 0.0 && std::isfinite(learning_rate),
          "learning_rate must be positive and finite");
  require(weight_decay >= 0.0 && std::isfinite(weight_decay),
          "weight_decay must be finite and not negative");
  require(batch_size > 0, "batch_size must be positive");
  require(eval_every > 0, "eval_every must be positive");
  require(patience > 0, "patience must be positive");
  require(min_relative_improvement >= 0.0 && min_relative_improvement < 1.0,
          "min_relative_improvement must be in [0, 1)");
  require(max_steps > 0, "max_steps must be positive");
  require(lr_decays >= 0, "lr_decays must not be negative");
  require(lr_decay_factor > 0.0 && lr_decay_factor < 1.0, "lr_decay_factor must be in (0, 1)");
  require(lr_decay_latest_step >= 0, "lr_decay_latest_step must not be negative");
  require(budget_steps >= 0, "budget_steps must not be negative");
  require(augment_shift_pixels >= 0, "augment_shift_pixels must not be negative");
  require(log_every > 0, "log_every must be positive");
  require(checkpoint_every >= 0, "checkpoint_every must not be negative");
  // The architecture now, before any data is loaded; the data's sizes are filled in from it later.
  ModelConfig architecture = model;
  architecture.state_dim = std::max(architecture.state_dim, 0);
  architecture.action_dim = std::max(architecture.action_dim, 1);
  architecture.vocabulary_size = std::max(architecture.vocabulary_size, 2);
  architecture.validate();
}

TrainingSet TrainingSet::split(const Dataset& data) {
  return {&data, data.train_indices, &data, data.validation_indices, {}};
}

TrainingSet TrainingSet::all(const Dataset& train, const Dataset* validation) {
  TrainingSet set;
  set.train_data = &train;
  set.train_indices.resize(train.samples.size());
  std::iota(set.train_indices.begin(), set.train_indices.end(), size_t{0});
  set.validation_data = validation;
  if (validation != nullptr) set.validation_indices = validation->validation_indices;
  return set;
}

std::vector<double> sampleWeightsFromFile(const std::string& path, const Dataset& data,
                                          const std::vector<size_t>& indices) {
  auto refuse = [&](const std::string& message) {
    throw std::invalid_argument("sample weights '" + path + "': " + message);
  };
  std::ifstream file(path);
  if (!file) refuse("cannot be read");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(file);
  } catch (const nlohmann::json::exception& error) {
    refuse(std::string("not JSON (") + error.what() + ")");
  }
  if (!json.is_object()) refuse("not a JSON object {\"sample id\": weight, ...}");
  std::vector<double> weights;
  weights.reserve(indices.size());
  for (size_t index : indices) {
    const std::string id = data.samples.at(index).id.str();
    const auto entry = json.find(id);
    if (entry == json.end()) refuse("no weight for training sample " + id);
    if (!entry->is_number()) refuse("the weight of " + id + " is not a number");
    const double weight = entry->get<double>();
    if (!(std::isfinite(weight) && weight > 0.0)) {
      refuse("the weight of " + id + " is " + entry->dump() + ", not finite and > 0");
    }
    weights.push_back(weight);
  }
  return weights;
}

int64_t guideBudgetSteps(int64_t standard_steps, double fraction) {
  if (!(fraction > 0.0 && std::isfinite(fraction))) {
    throw std::invalid_argument("guide budget fraction must be positive and finite");
  }
  return std::max<int64_t>(1, std::llround(static_cast<double>(standard_steps) * fraction));
}

TrainingResult train(const Dataset& data, const TrainingConfig& config,
                     const TrainingCallback& callback, const CancelToken* cancel) {
  return train(TrainingSet::split(data), config, callback, cancel);
}

TrainingResult train(const TrainingSet& set, const TrainingConfig& config,
                     const TrainingCallback& callback, const CancelToken* cancel) {
  config.validate();
  if (set.train_data == nullptr || set.train_indices.empty()) {
    throw std::invalid_argument("training set is empty");
  }
  checkIndices(set.train_data, set.train_indices, "train");
  checkIndices(set.validation_data, set.validation_indices, "validation");
  checkWeights(set);
  torch::set_num_threads(config.threads);
  if (config.tune_malloc) tuneMallocForTorch();
  // A file-size limit then fails the state's write, named, instead of killing the process.
  reportFileSizeLimitAsError();
  const bool states = !config.checkpoint_path.empty() || !config.resume_from.empty();
  const nlohmann::json inputs = states ? inputsJson(set) : nlohmann::json();
  const auto start = Clock::now();
  const size_t train_count = set.train_indices.size();
  const size_t batch_size = std::min(static_cast<size_t>(config.batch_size), train_count);
  const int64_t total_steps = config.budget_steps > 0 ? config.budget_steps : config.max_steps;

  std::optional<PolicyModel> model;
  LoopState loop;
  std::string optimizer_state;
  if (!config.resume_from.empty()) {
    ResumedState resumed = loadTrainingState(config.resume_from, config, set, inputs);
    model.emplace(std::move(resumed.model));
    loop = std::move(resumed.loop);
    optimizer_state = std::move(resumed.optimizer);
    setGlobalGeneratorState(resumed.generator);
  } else {
    model.emplace(
        PolicyModel::forData(config.model, *set.train_data, set.train_indices, config.seed));
    loop.rng.seed(config.seed ^ kDataOrderStream);
    torch::manual_seed(config.seed ^ kDropoutStream);  // dropout, when the model has any
    loop.learning_rate = config.learning_rate;
    loop.order.resize(train_count);
    std::iota(loop.order.begin(), loop.order.end(), size_t{0});
    std::shuffle(loop.order.begin(), loop.order.end(), loop.rng);
  }
  PolicyNetImpl& net = model->net();
  torch::optim::AdamW optimizer(
      net.parameters(),
      torch::optim::AdamWOptions(config.learning_rate).weight_decay(config.weight_decay));
  if (!optimizer_state.empty()) {
    torch::serialize::InputArchive archive;
    std::istringstream stream(optimizer_state);
    archive.load_from(stream);
    optimizer.load(archive);
  }
  auto setLearningRate = [&](double lr) {
    for (auto& group : optimizer.param_groups()) {
      static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
    }
  };
  setLearningRate(loop.learning_rate);
  const BatchEncoder& encoder = model->encoder();
  auto elapsed = [&] { return loop.elapsed_seconds + secondsSince(start); };
  auto checkpoint = [&] {
    if (!config.checkpoint_path.empty()) {
      saveTrainingState(config.checkpoint_path, config, set, inputs, *model, optimizer, loop,
                        elapsed());
    }
  };

  std::string stop_reason = config.budget_steps > 0 ? "budget" : "step_cap";
  double window_loss = 0.0, window_seconds = 0.0;
  int64_t window_steps = 0;
  std::vector<size_t> batch_indices(batch_size);
  // Equal weights are the unweighted loss, computed as such so the run is bit for bit the same.
  const bool weighted = !set.train_weights.empty() &&
                        std::adjacent_find(set.train_weights.begin(), set.train_weights.end(),
                                           std::not_equal_to<double>()) != set.train_weights.end();
  torch::Tensor batch_weights;
  if (weighted) batch_weights = torch::empty({static_cast<int64_t>(batch_size)}, torch::kFloat);
  while (loop.step < total_steps) {
    if (cancel != nullptr && cancel->cancelled()) {
      checkpoint();  // the state after the last whole step, so a later run resumes from here
      throw Cancelled();
    }
    const auto step_start = Clock::now();
    if (loop.cursor + batch_size > train_count) {
      std::shuffle(loop.order.begin(), loop.order.end(), loop.rng);
      loop.cursor = 0;
    }
    for (size_t i = 0; i < batch_size; ++i) {
      batch_indices[i] = set.train_indices[loop.order[loop.cursor + i]];
      if (weighted) {
        batch_weights[static_cast<int64_t>(i)] =
            static_cast<float>(set.train_weights[loop.order[loop.cursor + i]]);
      }
    }
    loop.cursor += batch_size;
    Batch batch = encoder.encode(*set.train_data, batch_indices);
    if (config.augment_shift_pixels > 0) {
      batch.images = shiftImages(batch.images, config.augment_shift_pixels, loop.rng);
    }
    net.train();
    optimizer.zero_grad();
    const auto loss = weighted ? net.loss(batch, batch_weights) : net.loss(batch);
    loss.backward();
    optimizer.step();
    net.eval();
    ++loop.step;
    window_loss += loss.item<double>();
    window_seconds += secondsSince(step_start);
    ++window_steps;

    const bool evaluate = loop.step % config.eval_every == 0 || loop.step == total_steps;
    const bool report = evaluate || loop.step % config.log_every == 0;
    TrainingProgress progress;
    if (evaluate) {
      progress.val_loss = validationLoss(*model, set);
      if (!std::isnan(progress.val_loss)) {
        loop.last_val = progress.val_loss;
        if (std::isnan(loop.best_val) || progress.val_loss < loop.best_val) {
          loop.best_val = progress.val_loss;
          if (config.restore_best) {
            loop.best_weights = weightsBlob(*model);
            loop.best_step = loop.step;
          }
        }
        if (progress.val_loss < loop.reference_val * (1.0 - config.min_relative_improvement)) {
          loop.reference_val = progress.val_loss;
          loop.evals_without_improvement = 0;
        } else {
          ++loop.evals_without_improvement;
        }
      }
    }
    if (report) {
      progress.step = loop.step;
      progress.total_steps = total_steps;
      progress.train_loss = window_loss / static_cast<double>(window_steps);
      progress.learning_rate = loop.learning_rate;
      progress.samples_per_second =
          static_cast<double>(window_steps * static_cast<int64_t>(batch_size)) / window_seconds;
      progress.elapsed_seconds = elapsed();
      window_loss = window_seconds = 0.0;
      window_steps = 0;
      if (evaluate) loop.evaluations.push_back(progress);
      if (config.print_progress) {
        std::printf(
            "[train] step %lld/%lld  loss %.5f  val %.5f  lr %.2g  %.0f samples/s  %.1f s\n",
            static_cast<long long>(progress.step), static_cast<long long>(total_steps),
            progress.train_loss, progress.val_loss, progress.learning_rate,
            progress.samples_per_second, progress.elapsed_seconds);
        std::fflush(stdout);
      }
    }
    bool converged = config.budget_steps == 0 && loop.evals_without_improvement >= config.patience;
    const int decays_done = static_cast<int>(loop.lr_decay_steps.size());
    const bool late = config.lr_decay_latest_step > 0 && decays_done == 0 &&
                      loop.step >= config.lr_decay_latest_step && loop.step < total_steps;
    if (config.budget_steps == 0 && decays_done < config.lr_decays && (converged || late)) {
      // A plateau (or the latest step) with decays left: go on at a lower rate instead.
      if (config.before_lr_decay) config.before_lr_decay(*model, loop.step, decays_done + 1);
      loop.learning_rate *= config.lr_decay_factor;
      setLearningRate(loop.learning_rate);
      loop.lr_decay_steps.push_back(loop.step);
      loop.evals_without_improvement = 0;
      converged = false;
      if (config.print_progress) {
        std::printf("[train] step %lld: learning rate decay %d/%d to %.3g (%s)\n",
                    static_cast<long long>(loop.step), decays_done + 1, config.lr_decays,
                    loop.learning_rate, late ? "latest step" : "plateau");
        std::fflush(stdout);
      }
    }
    if (config.checkpoint_every > 0 && loop.step % config.checkpoint_every == 0) checkpoint();
    if (report && callback) callback(progress);
    if (converged) {
      stop_reason = "converged";
      break;
    }
  }
  checkpoint();
  const double seconds = elapsed();
  int64_t restored_step = 0;
  if (config.restore_best && !loop.best_weights.empty()) {
    model.emplace(modelFromHeader(modelHeader(*model), loop.best_weights, "the best weights"));
    restored_step = loop.best_step;
  }
  TrainingResult result{
      std::move(*model), loop.step,           seconds,       stop_reason,
      loop.best_val,     loop.lr_decay_steps, loop.last_val, std::move(loop.evaluations)};
  result.restored_step = restored_step;
  return result;
}

}  // namespace ftncfm::models
