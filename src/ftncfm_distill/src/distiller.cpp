#include "ftncfm_distill/distiller.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <torch/optim/sgd.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "ftncfm_distill/cf_loss.h"
#include "ftncfm_distill/distill_checkpoint.h"
#include "ftncfm_distill/lr_schedule.h"
#include "ftncfm_distill/nearest_real.h"
#include "ftncfm_distill/plateau_tracker.h"
#include "ftncfm_distill/row_adamw.h"
#include "ftncfm_distill/seed_stream.h"
#include "ftncfm_distill/task_budgets.h"

namespace ftncfm {
namespace distill {
namespace {

uint64_t fnv1a64(const void* data, size_t size, uint64_t hash = 14695981039346656037ull) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 1099511628211ull;
  }
  return hash;
}

// What a checkpoint must agree on with the data it resumes on: per task the index, the sample
// count, the ids, p and the tensor shapes.
std::string dataFingerprint(const std::vector<RealTaskData>& tasks) {
  nlohmann::json json = nlohmann::json::array();
  for (const RealTaskData& task : tasks) {
    uint64_t ids = 14695981039346656037ull;
    for (const std::string& id : task.ids) ids = fnv1a64(id.data(), id.size() + 1, ids);
    const at::Tensor p = task.probabilities.to(at::kCPU, at::kDouble).contiguous();
    json.push_back({{"task_index", task.task_index},
                    {"samples", task.size()},
                    {"ids", ids},
                    {"p", fnv1a64(p.data_ptr(), p.numel() * sizeof(double))},
                    {"images", task.images.sizes().vec()},
                    {"states", task.states.sizes().vec()},
                    {"actions", task.actions.sizes().vec()}});
  }
  return json.dump();
}

std::string hex16(uint64_t value) {
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << value;
  return hex.str();
}

// What else a checkpoint must agree on, as 16 hex digits each: the frozen network's parameters
// (another guide) and the real samples' images, states and actions (the same ids ingested anew).
std::string tensorsHash(const std::vector<at::Tensor>& tensors) {
  uint64_t hash = 14695981039346656037ull;
  for (const at::Tensor& tensor : tensors) {
    const at::Tensor bytes = tensor.detach().to(at::kCPU).contiguous();
    hash = fnv1a64(bytes.data_ptr(), bytes.nbytes(), hash);
  }
  return hex16(hash);
}

// The phrasings the features are computed with, which a checkpoint must agree on: per task a hash
// of the real rows' instructions (which the synthetic rows started from them share).
std::string phrasingsHash(const std::vector<RealTaskData>& tasks) {
  uint64_t hash = 14695981039346656037ull;
  for (const RealTaskData& task : tasks) {
    for (const std::string& text : task.row_instructions) {
      hash = fnv1a64(text.data(), text.size() + 1, hash);
    }
    hash = fnv1a64("|", 1, hash);
  }
  return hex16(hash);
}

// h of the given rows (CPU int64 indices into texts) of a set, each under its own phrasing where
// the set has them (texts, one per row of the whole set), else under the task's instruction.
at::Tensor rowFeatures(FeatureNetwork& network, const at::Tensor& images, const at::Tensor& states,
                       const at::Tensor& actions, int64_t task,
                       const std::vector<std::string>& texts, const at::Tensor& rows) {
  if (texts.empty()) return network.features(images, states, actions, task);
  const at::Tensor cpu_rows = rows.to(at::kCPU, at::kLong).contiguous();
  const int64_t* row = cpu_rows.data_ptr<int64_t>();
  std::vector<std::string> chosen;
  chosen.reserve(static_cast<size_t>(cpu_rows.numel()));
  for (int64_t i = 0; i < cpu_rows.numel(); ++i) chosen.push_back(texts.at(row[i]));
  return network.featuresWithInstructions(images, states, actions, task, chosen);
}

at::Tensor rowRange(int64_t start, int64_t length) {
  return at::arange(start, start + length, at::TensorOptions(at::kLong));
}

std::string archiveBytes(torch::serialize::OutputArchive& archive) {
  std::ostringstream stream;
  archive.save_to(stream);
  return stream.str();
}

void loadArchive(torch::serialize::InputArchive& archive, const std::string& bytes) {
  std::istringstream stream(bytes);
  archive.load_from(stream);
}

template <typename Options>
void setLearningRate(torch::optim::Optimizer& optimizer, double lr) {
  for (auto& group : optimizer.param_groups()) static_cast<Options&>(group.options()).lr(lr);
}

void clearGradients(const std::vector<at::Tensor>& tensors) {
  for (const at::Tensor& tensor : tensors) {
    if (tensor.grad().defined()) tensor.mutable_grad() = at::Tensor();
  }
}

}  // namespace

std::string toString(DistillStatus status) {
  switch (status) {
    case DistillStatus::kIterationCap:
      return "iteration_cap";
    case DistillStatus::kPlateau:
      return "plateau";
    case DistillStatus::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

struct Distiller::Impl {
  Impl(FeatureNetwork& feature_network, std::vector<RealTaskData> real_tasks,
       DistillParams distill_params)
      : network(feature_network),
        real(std::move(real_tasks)),
        params(std::move(distill_params)),
        device(params.device),
        psi(feature_network.featureDim(), params.psi.norm,
            deriveSeed(params.seed, SeedStream::kPsiInit, 0), params.device),
        plateau(params.plateau_window, params.plateau_patience, params.plateau_min_improvement) {}

  FeatureNetwork& network;
  std::vector<RealTaskData> real;
  DistillParams params;
  at::Device device;
  SamplingNetwork psi;
  PlateauTracker plateau;
  std::vector<int64_t> budgets;
  std::vector<SyntheticTask> synthetic;
  // Per task, each synthetic row's phrasing (syntheticRowInstructions; empty: the task's).
  std::vector<std::vector<std::string>> synthetic_texts;
  // Descent: one row-wise AdamW per synthetic tensor, (images, states, actions) per task.
  std::vector<RowAdamW> synthetic_optimizers;
  std::vector<at::Tensor> probabilities;      // per task, renormalized, on device
  std::vector<at::Tensor> probabilities_cpu;  // the same on the CPU (draws)
  std::vector<at::Tensor> real_features;      // per task, normalized [N, D] on device
  // standardized_lr: per task the std of each state / action dimension over its real samples.
  std::vector<at::Tensor> state_scales, action_scales;
  std::string fingerprint;
  // tensorsHash of the network and of the real tasks, computed before the real tasks' inputs are
  // dropped (prepareRealFeatures) or at the first save or load before that.
  mutable std::string network_hash, contents_hash;
  std::unique_ptr<torch::optim::SGD> psi_optimizer;
  // The minibatch rows of each task and their gradients, between backward and step.
  struct MinibatchGradients {
    at::Tensor rows;  // CPU int64
    at::Tensor images, states, actions;
  };
  std::vector<MinibatchGradients> batches;
  int64_t iteration = 0;
  double last_loss = 0.0;
  // Of the last iteration, for progress (not part of the checkpointed state).
  struct Stats {
    std::vector<double> task_losses;
    double frequency_norm_mean = 0.0;
    double frequency_norm_std = 0.0;
    double synthetic_lr = 0.0;
    double psi_lr = 0.0;
  } stats;
  bool plateaued = false;
  bool resumed = false;

  void hashInputs() const {
    if (!network_hash.empty()) return;
    network_hash = tensorsHash(network.parameters());
    std::vector<at::Tensor> contents;
    for (const RealTaskData& task : real) {
      contents.insert(contents.end(), {task.images, task.states, task.actions});
    }
    contents_hash = tensorsHash(contents);
  }

  // Computes the real features once; false when cancelled in between chunks.
  bool prepareRealFeatures(const std::function<bool()>& cancelled) {
    if (real_features.size() == real.size()) return true;
    at::NoGradGuard no_grad;
    std::vector<at::Tensor> computed;
    for (const RealTaskData& task : real) {
      if (task.features.defined()) {
        computed.push_back(normalizeFeatures(task.features.to(device, at::kFloat)));
        continue;
      }
      std::vector<at::Tensor> chunks;
      for (int64_t start = 0; start < task.size(); start += params.feature_chunk) {
        if (cancelled && cancelled()) return false;
        const int64_t length = std::min(params.feature_chunk, task.size() - start);
        const at::Tensor images = imagesAsFloat(task.images.narrow(0, start, length).to(device));
        const at::Tensor states = task.states.narrow(0, start, length).to(device, at::kFloat);
        const at::Tensor actions = task.actions.narrow(0, start, length).to(device, at::kFloat);
        chunks.push_back(
            normalizeFeatures(rowFeatures(network, images, states, actions, task.task_index,
                                          task.row_instructions, rowRange(start, length))));
      }
      computed.push_back(at::cat(chunks, 0));
    }
    for (size_t k = 0; k < real.size(); ++k) {
      if (computed[k].size(1) != network.featureDim()) {
        throw std::runtime_error("real features of task " + std::to_string(real[k].task_index) +
                                 " have width " + std::to_string(computed[k].size(1)) +
                                 ", the network says " + std::to_string(network.featureDim()));
      }
    }
    real_features = std::move(computed);
    hashInputs();  // for checkpoints, while the inputs are here
    // Only the features are needed from here on; drop this copy's references to the inputs.
    for (RealTaskData& task : real) {
      task.images = task.states = task.actions = task.features = at::Tensor();
    }
    return true;
  }

  // The loss of one iteration's draws, accumulating the descent gradients into the synthetic
  // tensors and the ascent gradients (negated) into psi.
  double iterationLoss(int64_t at_iteration) {
    at::Generator generator = at::detail::createCPUGenerator(
        deriveSeed(params.seed, SeedStream::kIteration, static_cast<uint64_t>(at_iteration)));
    const at::Tensor frequencies =
        psi.frequencies(params.psi.frequencies, params.psi.frequency_scale, generator);
    // Tasks are differentiated one at a time against a leaf copy of t, so only one task's graph
    // is alive at once; psi then gets the summed gradient of t in one backward.
    const at::Tensor t = frequencies.detach().requires_grad_(true);
    const double tasks = static_cast<double>(real.size());
    double total = 0.0;
    stats.task_losses.assign(real.size(), 0.0);
    batches.assign(real.size(), MinibatchGradients());
    for (size_t k = 0; k < real.size(); ++k) {
      CharacteristicFunction real_cf;
      if (params.real_side == RealSide::kWeighted) {
        real_cf = characteristicFunction(real_features[k], t, probabilities[k]);
      } else {
        const at::Tensor rows =
            sampleByProbability(probabilities_cpu[k], params.real_batch, generator).to(device);
        real_cf = characteristicFunction(real_features[k].index_select(0, rows), t);
      }
      // The minibatch is copied out as fresh leaves, so the backward makes gradients of the
      // minibatch's size only (the row-wise AdamW then steps those rows).
      const SyntheticTask& task = synthetic[k];
      const at::Tensor rows =
          task.size() > params.synthetic_batch
              ? at::randperm(task.size(), generator, at::TensorOptions(at::kLong))
                    .narrow(0, 0, params.synthetic_batch)
              : at::arange(task.size(), at::TensorOptions(at::kLong));
      const at::Tensor device_rows = rows.to(device);
      // A part left out of the synthesis (DistillParams::synthesize) gets no gradient at all, so
      // the step leaves it at its init and no backward runs through it.
      const at::Tensor images =
          task.images.index_select(0, device_rows).requires_grad_(params.synthesize.images);
      const at::Tensor states =
          task.states.index_select(0, device_rows).requires_grad_(params.synthesize.states);
      const at::Tensor actions =
          task.actions.index_select(0, device_rows).requires_grad_(params.synthesize.actions);
      const at::Tensor synthetic_features = normalizeFeatures(
          rowFeatures(network, images, states, actions, task.task_index, synthetic_texts[k], rows));
      const at::Tensor task_loss =
          cfLoss(real_cf, characteristicFunction(synthetic_features, t), params.loss);
      const at::Tensor loss = task_loss / tasks;
      loss.backward();
      total += loss.item<double>();
      stats.task_losses[k] = task_loss.item<double>();
      batches[k] = {rows, images.grad(), states.grad(), actions.grad()};
    }
    frequencies.backward(-t.grad());
    const at::Tensor norms = t.detach().norm(2, {1});
    stats.frequency_norm_mean = norms.mean().item<double>();
    stats.frequency_norm_std = norms.numel() > 1 ? norms.std().item<double>() : 0.0;
    return total;
  }

  double step() {
    prepareRealFeatures({});
    stats.synthetic_lr = scheduledLr(params.synthetic_schedule, params.synthetic_lr, iteration,
                                     params.max_iterations);
    stats.psi_lr =
        scheduledLr(params.psi_schedule, params.psi_lr, iteration, params.max_iterations);
    setLearningRate<torch::optim::SGDOptions>(*psi_optimizer, stats.psi_lr);
    clearGradients(psi.parameters());
    const double loss = iterationLoss(iteration);
    RowAdamWOptions options;
    options.lr = stats.synthetic_lr;
    options.beta1 = params.synthetic_beta1;
    options.beta2 = params.synthetic_beta2;
    options.weight_decay = params.synthetic_weight_decay;
    for (size_t k = 0; k < synthetic.size(); ++k) {
      const MinibatchGradients& batch = batches[k];
      const at::Tensor* grads[3] = {&batch.images, &batch.states, &batch.actions};
      for (size_t part = 0; part < 3; ++part) {
        if (!grads[part]->defined()) continue;  // ignored by the network, or not synthesized
        RowAdamWOptions part_options = options;
        if (part == 0) {  // pixels stay in [0, 1]
          part_options.clamp_min = 0.0;
          part_options.clamp_max = 1.0;
        } else if (params.standardized_lr) {
          part_options.lr_scale = part == 1 ? state_scales[k] : action_scales[k];
        }
        synthetic_optimizers[3 * k + part].step(batch.rows, *grads[part], part_options);
      }
    }
    batches.clear();
    psi_optimizer->step();
    clearGradients(psi.parameters());
    ++iteration;
    last_loss = loss;
    if (plateau.update(loss)) plateaued = true;
    return loss;
  }

  std::vector<std::pair<std::string, at::Tensor>> namedTensors() const {
    std::vector<std::pair<std::string, at::Tensor>> named;
    for (size_t k = 0; k < synthetic.size(); ++k) {
      const std::string prefix = "synthetic/" + std::to_string(k) + "/";
      named.emplace_back(prefix + "images", synthetic[k].images);
      named.emplace_back(prefix + "states", synthetic[k].states);
      named.emplace_back(prefix + "actions", synthetic[k].actions);
      const char* parts[3] = {"images", "states", "actions"};
      for (size_t part = 0; part < 3; ++part) {
        const RowAdamW& optimizer = synthetic_optimizers[3 * k + part];
        const std::string name = prefix + parts[part] + "/";
        named.emplace_back(name + "exp_avg", optimizer.expAvg());
        named.emplace_back(name + "exp_avg_sq", optimizer.expAvgSq());
        named.emplace_back(name + "steps", optimizer.steps());
      }
    }
    for (const auto& [name, tensor] : psi.namedState()) named.emplace_back("psi/" + name, tensor);
    return named;
  }

  void save(const std::string& path) const {
    hashInputs();
    const PlateauTracker::State& tracker = plateau.state();
    const nlohmann::json header = {
        {"iteration", iteration},
        {"last_loss", last_loss},
        {"plateaued", plateaued},
        {"plateau",
         {{"best", tracker.best},
          {"has_best", tracker.has_best},
          {"stale_windows", tracker.stale_windows},
          {"window_sum", tracker.window_sum},
          {"window_count", tracker.window_count}}},
        {"budgets", budgets},
        {"trajectory", trajectoryJson(params)},
        {"data", fingerprint},
        {"network", network_hash},
        {"contents", contents_hash},
        {"phrasings", phrasingsHash(real)},
        {"params", paramsJson(params)},
    };
    DistillCheckpoint checkpoint;
    checkpoint.header = header.dump();
    torch::serialize::OutputArchive tensors;
    for (const auto& [name, tensor] : namedTensors()) tensors.write(name, tensor.detach().cpu());
    checkpoint.blobs["tensors"] = archiveBytes(tensors);
    torch::serialize::OutputArchive psi_state;
    psi_optimizer->save(psi_state);
    checkpoint.blobs["psi_optimizer"] = archiveBytes(psi_state);
    writeDistillCheckpoint(path, checkpoint);
  }

  void load(const std::string& path) {
    const DistillCheckpoint checkpoint = readDistillCheckpoint(path);
    const nlohmann::json header = nlohmann::json::parse(checkpoint.header);
    if (header.at("trajectory").get<std::string>() != trajectoryJson(params)) {
      throw std::runtime_error(
          "distill checkpoint '" + path +
          "' was written with other parameters: " + header.at("trajectory").get<std::string>());
    }
    if (header.at("data").get<std::string>() != fingerprint) {
      throw std::runtime_error("distill checkpoint '" + path +
                               "' was written for other real data (ids, p or shapes differ)");
    }
    // Checkpoints written before these keys existed are resumed on the checks above.
    hashInputs();
    if (header.contains("network") && header.at("network").get<std::string>() != network_hash) {
      throw std::runtime_error("distill checkpoint '" + path +
                               "' was written with another feature network (the guide's "
                               "parameters differ)");
    }
    if (header.contains("contents") && header.at("contents").get<std::string>() != contents_hash) {
      throw std::runtime_error("distill checkpoint '" + path +
                               "' was written for other real data (the images, states or "
                               "actions of its samples differ)");
    }
    // Before lab log entry 16 the synthetic rows were encoded with the task's one phrasing; such a
    // run cannot go on with their own.
    if (!header.contains("phrasings")) {
      throw std::runtime_error("distill checkpoint '" + path +
                               "' was written before synthetic samples were encoded with their "
                               "real init's phrasing; remove it to distill again");
    }
    if (header.at("phrasings").get<std::string>() != phrasingsHash(real)) {
      throw std::runtime_error("distill checkpoint '" + path +
                               "' was written for other real data (the samples' instructions "
                               "differ)");
    }
    for (const char* blob : {"tensors", "psi_optimizer"}) {
      if (checkpoint.blobs.count(blob) == 0) {
        throw std::runtime_error("distill checkpoint '" + path + "' lacks '" + blob + "'");
      }
    }
    torch::serialize::InputArchive tensors;
    loadArchive(tensors, checkpoint.blobs.at("tensors"));
    {
      at::NoGradGuard no_grad;
      std::vector<std::pair<std::string, at::Tensor>> psi_state;
      for (auto& [name, tensor] : namedTensors()) {
        at::Tensor stored;
        tensors.read(name, stored);
        if (stored.sizes() != tensor.sizes() || stored.dtype() != tensor.dtype()) {
          throw std::runtime_error("distill checkpoint '" + path + "': '" + name +
                                   "' has another shape or type");
        }
        if (name.rfind("psi/", 0) == 0) {
          psi_state.emplace_back(name.substr(4), stored);
        } else {
          tensor.copy_(stored);
        }
      }
      psi.loadState(psi_state);
    }
    torch::serialize::InputArchive psi_state;
    loadArchive(psi_state, checkpoint.blobs.at("psi_optimizer"));
    psi_optimizer->load(psi_state);

    iteration = header.at("iteration").get<int64_t>();
    last_loss = header.at("last_loss").get<double>();
    plateaued = header.at("plateaued").get<bool>();
    const nlohmann::json& tracker = header.at("plateau");
    PlateauTracker::State state;
    state.best = tracker.at("best").get<double>();
    state.has_best = tracker.at("has_best").get<bool>();
    state.stale_windows = tracker.at("stale_windows").get<int64_t>();
    state.window_sum = tracker.at("window_sum").get<double>();
    state.window_count = tracker.at("window_count").get<int64_t>();
    plateau.setState(state);
    resumed = true;
  }

  std::vector<DistilledTask> distilledTasks() {
    prepareRealFeatures({});
    at::NoGradGuard no_grad;
    std::vector<DistilledTask> result;
    for (size_t k = 0; k < synthetic.size(); ++k) {
      const SyntheticTask& live = synthetic[k];
      DistilledTask task;
      task.synthetic = live;
      task.synthetic.images = live.images.detach().clone();
      task.synthetic.states = live.states.detach().clone();
      task.synthetic.actions = live.actions.detach().clone();
      at::Tensor features;
      std::vector<at::Tensor> chunks;
      for (int64_t start = 0; start < live.size(); start += params.feature_chunk) {
        const int64_t length = std::min(params.feature_chunk, live.size() - start);
        chunks.push_back(normalizeFeatures(
            rowFeatures(network, task.synthetic.images.narrow(0, start, length),
                        task.synthetic.states.narrow(0, start, length),
                        task.synthetic.actions.narrow(0, start, length), live.task_index,
                        synthetic_texts[k], rowRange(start, length))));
      }
      const NearestReal nearest = nearestReal(at::cat(chunks, 0), real_features[k]);
      task.nearest_rows = nearest.rows;
      task.nearest_distances = nearest.distances;
      for (int64_t row : nearest.rows) task.nearest_ids.push_back(real[k].ids[row]);
      result.push_back(std::move(task));
    }
    return result;
  }
};

Distiller::Distiller(FeatureNetwork& network, std::vector<RealTaskData> tasks, DistillParams params,
                     std::vector<int64_t> budgets) {
  validate(params);
  if (tasks.empty()) throw std::invalid_argument("distill: no tasks");
  if (network.featureDim() <= 0) throw std::invalid_argument("distill: featureDim must be > 0");
  for (const RealTaskData& task : tasks) validate(task);
  for (const at::Tensor& parameter : network.parameters()) {
    parameter.requires_grad_(false);
  }
  impl_ = std::make_unique<Impl>(network, std::move(tasks), std::move(params));
  Impl& s = *impl_;
  std::vector<int64_t> counts;
  for (const RealTaskData& task : s.real) counts.push_back(task.size());
  if (budgets.empty()) {
    s.budgets = taskBudgets(counts, s.params.ratio);
  } else {
    if (budgets.size() != counts.size()) {
      throw std::invalid_argument("distill: " + std::to_string(budgets.size()) + " budgets for " +
                                  std::to_string(counts.size()) + " tasks");
    }
    for (size_t k = 0; k < budgets.size(); ++k) {
      if (budgets[k] < 1 || budgets[k] > counts[k]) {
        throw std::invalid_argument("distill: budget " + std::to_string(budgets[k]) + " of task '" +
                                    s.real[k].task + "' is outside [1, " +
                                    std::to_string(counts[k]) + "]");
      }
    }
    s.budgets = std::move(budgets);
  }
  for (size_t k = 0; k < s.real.size(); ++k) {
    const RealTaskData& task = s.real[k];
    s.probabilities_cpu.push_back(
        normalizeProbabilities(task.probabilities.to(at::kCPU, at::kDouble)));
    s.probabilities.push_back(s.probabilities_cpu.back().to(s.device, at::kFloat));
    s.synthetic.push_back(initializeSyntheticTask(
        task, s.budgets[k], s.params.init, s.params.init_noise_std,
        deriveSeed(s.params.seed, SeedStream::kInit, static_cast<uint64_t>(k)), s.params.device));
    s.synthetic_texts.push_back(syntheticRowInstructions(s.synthetic.back(), task));
    // Population std in double, as the Python reference computes it.
    const auto spread = [&](const at::Tensor& values) {
      return values.to(at::kCPU, at::kDouble).std(0, /*unbiased=*/false).to(s.device, at::kFloat);
    };
    s.state_scales.push_back(spread(task.states));
    s.action_scales.push_back(spread(task.actions));
    s.synthetic_optimizers.emplace_back(s.synthetic.back().images);
    s.synthetic_optimizers.emplace_back(s.synthetic.back().states);
    s.synthetic_optimizers.emplace_back(s.synthetic.back().actions);
  }
  s.fingerprint = dataFingerprint(s.real);
  s.psi_optimizer = std::make_unique<torch::optim::SGD>(
      s.psi.parameters(), torch::optim::SGDOptions(s.params.psi_lr)
                              .momentum(s.params.psi_momentum)
                              .weight_decay(s.params.psi_weight_decay));
}

Distiller::~Distiller() = default;

DistillResult Distiller::run(const DistillCallbacks& callbacks) {
  Impl& s = *impl_;
  const bool checkpoints = !s.params.checkpoint_path.empty();
  if (checkpoints && s.params.resume && s.iteration == 0 && !s.resumed &&
      std::filesystem::exists(s.params.checkpoint_path)) {
    s.load(s.params.checkpoint_path);
  }
  DistillResult result;
  result.resumed = s.resumed;
  auto finish = [&](DistillStatus status) {
    result.status = status;
    result.iterations = s.iteration;
    result.final_loss = s.last_loss;
    if (status == DistillStatus::kCancelled) {
      for (const SyntheticTask& live : s.synthetic) {
        DistilledTask task;
        task.synthetic = live;
        task.synthetic.images = live.images.detach().clone();
        task.synthetic.states = live.states.detach().clone();
        task.synthetic.actions = live.actions.detach().clone();
        result.tasks.push_back(std::move(task));
      }
    } else {
      result.tasks = s.distilledTasks();
    }
    return result;
  };
  if (!s.prepareRealFeatures(callbacks.cancelled)) return finish(DistillStatus::kCancelled);

  const auto start = std::chrono::steady_clock::now();
  const int64_t first = s.iteration;
  int64_t saved = s.iteration;
  while (s.iteration < s.params.max_iterations && !s.plateaued) {
    if (callbacks.cancelled && callbacks.cancelled()) {
      if (checkpoints && saved != s.iteration) s.save(s.params.checkpoint_path);
      return finish(DistillStatus::kCancelled);
    }
    const double loss = s.step();
    if (checkpoints && s.iteration % s.params.checkpoint_every == 0) {
      s.save(s.params.checkpoint_path);
      saved = s.iteration;
    }
    if (callbacks.progress) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      DistillProgress progress;
      progress.iteration = s.iteration;
      progress.max_iterations = s.params.max_iterations;
      progress.loss = loss;
      progress.task_losses = s.stats.task_losses;
      progress.frequency_norm_mean = s.stats.frequency_norm_mean;
      progress.frequency_norm_std = s.stats.frequency_norm_std;
      progress.synthetic_lr = s.stats.synthetic_lr;
      progress.psi_lr = s.stats.psi_lr;
      progress.elapsed_seconds = elapsed;
      progress.eta_seconds = elapsed / static_cast<double>(s.iteration - first) *
                             static_cast<double>(s.params.max_iterations - s.iteration);
      callbacks.progress(progress);
    }
  }
  if (checkpoints && saved != s.iteration) s.save(s.params.checkpoint_path);
  return finish(s.plateaued ? DistillStatus::kPlateau : DistillStatus::kIterationCap);
}

double Distiller::step() { return impl_->step(); }

void Distiller::saveCheckpoint(const std::string& path) const { impl_->save(path); }

void Distiller::loadCheckpoint(const std::string& path) { impl_->load(path); }

int64_t Distiller::iteration() const { return impl_->iteration; }
bool Distiller::plateaued() const { return impl_->plateaued; }
const std::vector<int64_t>& Distiller::budgets() const { return impl_->budgets; }
const std::vector<SyntheticTask>& Distiller::synthetic() const { return impl_->synthetic; }
SamplingNetwork& Distiller::psi() { return impl_->psi; }
const DistillParams& Distiller::params() const { return impl_->params; }

const at::Tensor& Distiller::realFeatures(size_t task) {
  impl_->prepareRealFeatures({});
  return impl_->real_features.at(task);
}

std::vector<DistilledTask> Distiller::distilledTasks() { return impl_->distilledTasks(); }

DistillResult distill(FeatureNetwork& network, std::vector<RealTaskData> tasks,
                      const DistillParams& params, const DistillCallbacks& callbacks) {
  return Distiller(network, std::move(tasks), params).run(callbacks);
}

}  // namespace distill
}  // namespace ftncfm
