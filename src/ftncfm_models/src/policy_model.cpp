#include "ftncfm_models/policy_model.h"

#include <algorithm>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "checkpoint_file.h"
#include "ftncfm_models/policy_net.h"
#include "policy_model_io.h"

namespace ftncfm::models {
namespace {

constexpr char kPolicyKind[] = "policy_model";
constexpr int64_t kInferenceChunk = 256;

ModelConfig completed(ModelConfig config, const Vocabulary& vocabulary, const Normalizer& state,
                      const Normalizer& action) {
  config.state_dim = static_cast<int>(state.size());
  config.action_dim = static_cast<int>(action.size());
  config.vocabulary_size = static_cast<int>(vocabulary.size());
  config.validate();
  return config;
}

}  // namespace

nlohmann::json configJson(const ModelConfig& c) {
  return {{"image_encoder", c.image_encoder},
          {"image_width", c.image_width},
          {"image_height", c.image_height},
          {"cnn_channels", c.cnn_channels},
          {"cnn_strides", c.cnn_strides},
          {"coordinate_channels", c.coordinate_channels},
          {"keypoints", c.keypoints},
          {"film_condition", c.film_condition},
          {"d_model", c.d_model},
          {"heads", c.heads},
          {"layers", c.layers},
          {"feedforward", c.feedforward},
          {"dropout", c.dropout},
          {"max_instruction_tokens", c.max_instruction_tokens},
          {"action_hidden", c.action_hidden},
          {"state_dim", c.state_dim},
          {"action_dim", c.action_dim},
          {"vocabulary_size", c.vocabulary_size}};
}

namespace {

ModelConfig configFromJson(const nlohmann::json& j) {
  ModelConfig c;
  j.at("image_encoder").get_to(c.image_encoder);
  j.at("image_width").get_to(c.image_width);
  j.at("image_height").get_to(c.image_height);
  j.at("cnn_channels").get_to(c.cnn_channels);
  // Checkpoints written before strides were configurable used stride 2 everywhere (= empty).
  if (j.contains("cnn_strides")) j.at("cnn_strides").get_to(c.cnn_strides);
  j.at("coordinate_channels").get_to(c.coordinate_channels);
  j.at("keypoints").get_to(c.keypoints);
  // Checkpoints written before the option existed condition on the mean word embedding.
  if (j.contains("film_condition")) j.at("film_condition").get_to(c.film_condition);
  j.at("d_model").get_to(c.d_model);
  j.at("heads").get_to(c.heads);
  j.at("layers").get_to(c.layers);
  j.at("feedforward").get_to(c.feedforward);
  j.at("dropout").get_to(c.dropout);
  j.at("max_instruction_tokens").get_to(c.max_instruction_tokens);
  j.at("action_hidden").get_to(c.action_hidden);
  j.at("state_dim").get_to(c.state_dim);
  j.at("action_dim").get_to(c.action_dim);
  j.at("vocabulary_size").get_to(c.vocabulary_size);
  return c;
}

nlohmann::json normalizerJson(const Normalizer& n) { return {{"mean", n.mean}, {"std", n.std}}; }

Normalizer normalizerFromJson(const nlohmann::json& j) {
  Normalizer n;
  j.at("mean").get_to(n.mean);
  j.at("std").get_to(n.std);
  if (n.mean.size() != n.std.size())
    throw std::invalid_argument("normalizer mean/std sizes differ");
  return n;
}

}  // namespace

std::string globalGeneratorState() {
  auto generator = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(generator.mutex());
  const auto state = generator.get_state().contiguous();
  return std::string(reinterpret_cast<const char*>(state.data_ptr<uint8_t>()),
                     static_cast<size_t>(state.numel()));
}

void setGlobalGeneratorState(const std::string& bytes) {
  auto generator = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(generator.mutex());
  auto state = torch::empty({static_cast<int64_t>(bytes.size())}, torch::kUInt8);
  std::memcpy(state.data_ptr<uint8_t>(), bytes.data(), bytes.size());
  generator.set_state(state);
}

namespace {

// Draws initial weights from `seed` without disturbing the process's global generator.
template <typename Make>
auto withSeededGenerator(uint64_t seed, Make make) {
  const std::string saved = globalGeneratorState();
  torch::manual_seed(seed);
  auto result = make();
  setGlobalGeneratorState(saved);
  return result;
}

}  // namespace

void setTorchThreads(int threads) {
  if (threads <= 0) throw std::invalid_argument("thread count must be positive");
  torch::set_num_threads(threads);
}

struct PolicyModel::Impl {
  Impl(ModelConfig config, Vocabulary vocabulary, Normalizer state, Normalizer action,
       ModelMetadata metadata)
      : encoder(config, vocabulary, state, action),
        metadata(std::move(metadata)),
        net(encoder.config()) {
    net->eval();
  }
  BatchEncoder encoder;
  ModelMetadata metadata;
  PolicyNet net;
};

PolicyModel::PolicyModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

PolicyModel::PolicyModel(ModelConfig config, Vocabulary vocabulary, Normalizer state_normalizer,
                         Normalizer action_normalizer, ModelMetadata metadata, uint64_t seed) {
  config = completed(std::move(config), vocabulary, state_normalizer, action_normalizer);
  impl_ = withSeededGenerator(seed, [&] {
    return std::make_unique<Impl>(std::move(config), std::move(vocabulary),
                                  std::move(state_normalizer), std::move(action_normalizer),
                                  std::move(metadata));
  });
}

PolicyModel PolicyModel::forData(const ModelConfig& config, const Dataset& data,
                                 const std::vector<size_t>& indices, uint64_t seed) {
  if (indices.empty()) throw std::invalid_argument("PolicyModel::forData: no samples");
  std::vector<std::string> instructions;
  std::vector<const std::vector<float>*> states, actions;
  for (size_t index : indices) {
    if (index >= data.samples.size()) {
      throw std::out_of_range("PolicyModel::forData: sample index " + std::to_string(index) +
                              " >= data set size " + std::to_string(data.samples.size()));
    }
    const Sample& sample = data.samples[index];
    instructions.push_back(sample.obs.instruction);
    states.push_back(&sample.obs.state);
    actions.push_back(&sample.action);
  }
  ModelMetadata metadata{data.state_names, data.action_names, data.control_rate_hz};
  return PolicyModel(config, Vocabulary::build(instructions), Normalizer::fit(states),
                     Normalizer::fit(actions), std::move(metadata), seed);
}

PolicyModel::PolicyModel(PolicyModel&&) noexcept = default;
PolicyModel& PolicyModel::operator=(PolicyModel&&) noexcept = default;
PolicyModel::~PolicyModel() = default;

PolicyModel PolicyModel::clone() const {
  auto impl = withSeededGenerator(0, [this] {
    return std::make_unique<Impl>(config(), vocabulary(), stateNormalizer(), actionNormalizer(),
                                  metadata());
  });
  torch::NoGradGuard no_grad;
  const auto source = impl_->net->parameters();
  auto target = impl->net->parameters();
  for (size_t i = 0; i < source.size(); ++i) target[i].copy_(source[i]);
  return PolicyModel(std::move(impl));
}

nlohmann::json modelHeader(const PolicyModel& model) {
  const auto& meta = model.metadata();
  return {{"config", configJson(model.config())},
          {"vocabulary", model.vocabulary().wordList()},
          {"state_normalizer", normalizerJson(model.stateNormalizer())},
          {"action_normalizer", normalizerJson(model.actionNormalizer())},
          {"state_names", meta.state_names},
          {"action_names", meta.action_names},
          {"control_rate_hz", meta.control_rate_hz},
          {"parameter_count", model.parameterCount()}};
}

std::string weightsBlob(const PolicyModel& model) {
  torch::serialize::OutputArchive archive;
  model.net().save(archive);
  std::ostringstream stream;
  archive.save_to(stream);
  return stream.str();
}

PolicyModel modelFromHeader(const nlohmann::json& header, const std::string& weights,
                            const std::string& path) {
  ModelConfig config;
  Vocabulary vocabulary;
  Normalizer state, action;
  ModelMetadata metadata;
  try {
    config = configFromJson(header.at("config"));
    vocabulary = Vocabulary::fromWords(header.at("vocabulary").get<std::vector<std::string>>());
    state = normalizerFromJson(header.at("state_normalizer"));
    action = normalizerFromJson(header.at("action_normalizer"));
    header.at("state_names").get_to(metadata.state_names);
    header.at("action_names").get_to(metadata.action_names);
    header.at("control_rate_hz").get_to(metadata.control_rate_hz);
  } catch (const std::exception& error) {
    throw std::runtime_error("checkpoint '" + path + "' has a bad header: " + error.what());
  }
  if (config.state_dim != static_cast<int>(state.size()) ||
      config.action_dim != static_cast<int>(action.size()) ||
      config.vocabulary_size != static_cast<int>(vocabulary.size())) {
    throw std::runtime_error("checkpoint '" + path +
                             "' has a header whose sizes disagree with its config");
  }
  PolicyModel model(config, std::move(vocabulary), std::move(state), std::move(action),
                    std::move(metadata), 0);
  try {
    torch::serialize::InputArchive archive;
    std::istringstream stream(weights);
    archive.load_from(stream);
    model.net().load(archive);
  } catch (const std::exception& error) {
    throw std::runtime_error("checkpoint '" + path +
                             "' has weights that do not fit its config: " + error.what());
  }
  model.net().eval();
  return model;
}

void PolicyModel::save(const std::string& path) const {
  CheckpointFile file;
  file.kind = kPolicyKind;
  file.version = kPolicyCheckpointVersion;
  file.header = modelHeader(*this).dump();
  file.blobs["weights"] = weightsBlob(*this);
  writeCheckpointFile(path, file);
}

PolicyModel PolicyModel::load(const std::string& path) {
  const CheckpointFile file = readCheckpointFile(path, kPolicyKind, kPolicyCheckpointVersion);
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(file.header);
  } catch (const std::exception& error) {
    throw std::runtime_error("checkpoint '" + path + "' has an unreadable header: " + error.what());
  }
  const auto weights = file.blobs.find("weights");
  if (weights == file.blobs.end()) {
    throw std::runtime_error("checkpoint '" + path + "' has no weights");
  }
  return modelFromHeader(header, weights->second, path);
}

std::vector<std::vector<float>> PolicyModel::predict(
    const std::vector<Observation>& observations) const {
  torch::NoGradGuard no_grad;
  std::vector<std::vector<float>> actions;
  actions.reserve(observations.size());
  for (size_t start = 0; start < observations.size(); start += kInferenceChunk) {
    std::vector<const Observation*> chunk;
    for (size_t i = start; i < std::min(observations.size(), start + kInferenceChunk); ++i) {
      chunk.push_back(&observations[i]);
    }
    const auto rows =
        impl_->encoder.denormalizeActions(impl_->net->forward(impl_->encoder.encode(chunk)));
    actions.insert(actions.end(), rows.begin(), rows.end());
  }
  return actions;
}

std::vector<float> PolicyModel::act(const Observation& observation) const {
  torch::NoGradGuard no_grad;
  return impl_->encoder
      .denormalizeActions(impl_->net->forward(impl_->encoder.encode({&observation})))
      .front();
}

namespace {

std::vector<std::vector<float>> rowsOf(const torch::Tensor& matrix) {
  const auto m = matrix.detach().contiguous();
  std::vector<std::vector<float>> rows(static_cast<size_t>(m.size(0)));
  const float* data = m.data_ptr<float>();
  const auto dim = static_cast<size_t>(m.size(1));
  for (size_t i = 0; i < rows.size(); ++i) rows[i].assign(data + i * dim, data + (i + 1) * dim);
  return rows;
}

// Applies `compute` to chunks of data.samples[indices] and stacks the resulting rows.
template <typename Compute>
std::vector<std::vector<float>> chunkedRows(const BatchEncoder& encoder, const Dataset& data,
                                            const std::vector<size_t>& indices, Compute compute) {
  torch::NoGradGuard no_grad;
  std::vector<std::vector<float>> rows;
  rows.reserve(indices.size());
  for (size_t start = 0; start < indices.size(); start += kInferenceChunk) {
    const std::vector<size_t> chunk(
        indices.begin() + static_cast<std::ptrdiff_t>(start),
        indices.begin() +
            static_cast<std::ptrdiff_t>(std::min(indices.size(), start + kInferenceChunk)));
    const auto part = rowsOf(compute(encoder.encode(data, chunk)));
    rows.insert(rows.end(), part.begin(), part.end());
  }
  return rows;
}

}  // namespace

std::vector<std::vector<float>> PolicyModel::embeddings(const Dataset& data,
                                                        const std::vector<size_t>& indices) const {
  return chunkedRows(impl_->encoder, data, indices,
                     [this](const Batch& batch) { return impl_->net->embed(batch); });
}

std::vector<std::vector<float>> PolicyModel::features(const Dataset& data,
                                                      const std::vector<size_t>& indices) const {
  return chunkedRows(impl_->encoder, data, indices,
                     [this](const Batch& batch) { return impl_->net->features(batch); });
}

double PolicyModel::loss(const Dataset& data, const std::vector<size_t>& indices) const {
  torch::NoGradGuard no_grad;
  double total = 0.0;
  for (size_t start = 0; start < indices.size(); start += kInferenceChunk) {
    const std::vector<size_t> chunk(
        indices.begin() + static_cast<std::ptrdiff_t>(start),
        indices.begin() +
            static_cast<std::ptrdiff_t>(std::min(indices.size(), start + kInferenceChunk)));
    total += impl_->net->loss(impl_->encoder.encode(data, chunk)).item<double>() *
             static_cast<double>(chunk.size());
  }
  return indices.empty() ? 0.0 : total / static_cast<double>(indices.size());
}

size_t PolicyModel::parameterCount() const {
  size_t count = 0;
  for (const auto& p : impl_->net->parameters()) count += static_cast<size_t>(p.numel());
  return count;
}

std::vector<float> PolicyModel::flatParameters() const {
  std::vector<float> flat;
  flat.reserve(parameterCount());
  for (const auto& p : impl_->net->parameters()) {
    const auto values = p.detach().contiguous();
    flat.insert(flat.end(), values.data_ptr<float>(), values.data_ptr<float>() + values.numel());
  }
  return flat;
}

const ModelConfig& PolicyModel::config() const { return impl_->encoder.config(); }
const Vocabulary& PolicyModel::vocabulary() const { return impl_->encoder.vocabulary(); }
const Normalizer& PolicyModel::stateNormalizer() const { return impl_->encoder.stateNormalizer(); }
const Normalizer& PolicyModel::actionNormalizer() const {
  return impl_->encoder.actionNormalizer();
}
const ModelMetadata& PolicyModel::metadata() const { return impl_->metadata; }
PolicyNetImpl& PolicyModel::net() { return *impl_->net; }
const PolicyNetImpl& PolicyModel::net() const { return *impl_->net; }
const BatchEncoder& PolicyModel::encoder() const { return impl_->encoder; }

}  // namespace ftncfm::models
