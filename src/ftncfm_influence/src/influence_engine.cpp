#include "ftncfm_influence/influence_engine.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/lissa.h"
#include "ftncfm_influence/policy_problem.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::influence {

using models::PolicyModel;

struct InfluenceEngine::Impl {
  Impl(const std::string& dataset_path, const std::string& model_path)
      : dataset(loadDatasetCache(dataset_path, &info)), model(PolicyModel::load(model_path)) {
    dataset_id = info.id;
    problem = makePolicyProblem(model, dataset);
    train.assign(dataset.train_indices.begin(), dataset.train_indices.end());
  }
  DatasetCacheInfo info;
  Dataset dataset;
  PolicyModel model;
  std::string dataset_id;
  influence::RegressionProblem problem;
  std::vector<int64_t> train;
};

InfluenceEngine::InfluenceEngine(const std::string& dataset_path, const std::string& model_path)
    : impl_(std::make_unique<Impl>(dataset_path, model_path)) {}
InfluenceEngine::~InfluenceEngine() = default;

const Dataset& InfluenceEngine::dataset() const { return impl_->dataset; }
const std::string& InfluenceEngine::datasetId() const { return impl_->dataset_id; }
size_t InfluenceEngine::parameterCount() const { return impl_->model.parameterCount(); }

namespace {

LissaParams withSeed(LissaParams p, uint64_t seed) {
  p.seed = seed;
  return p;
}

at::Tensor directionTensor(const std::vector<float>& values, size_t parameters,
                           at::ScalarType dtype, const char* what) {
  if (values.size() != parameters) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(values.size()) +
                                " entries, the model has " + std::to_string(parameters) +
                                " parameters");
  }
  auto direction = at::empty({static_cast<int64_t>(values.size())}, at::kFloat);
  std::memcpy(direction.data_ptr<float>(), values.data(), values.size() * sizeof(float));
  return direction.to(dtype);
}

// Chunked directional derivatives over the positions of a list (the layout score() documents).
std::vector<double> chunkedDerivatives(const RegressionProblem& problem,
                                       const at::Tensor& direction,
                                       const std::vector<int64_t>& indices,
                                       const influence::ScoringOptions& options,
                                       const InfluenceEngine::ChunkCallback& after_chunk) {
  if (options.chunk_size <= 0) throw std::invalid_argument("chunk_size must be positive");
  const auto chunk_size = static_cast<size_t>(options.chunk_size);
  std::vector<double> scores;
  scores.reserve(indices.size());
  const size_t chunks = (indices.size() + chunk_size - 1) / chunk_size;
  for (size_t c = 0; c < chunks; ++c) {
    const size_t begin = c * chunk_size;
    const size_t end = std::min(indices.size(), begin + chunk_size);
    const std::vector<int64_t> chunk(indices.begin() + static_cast<std::ptrdiff_t>(begin),
                                     indices.begin() + static_cast<std::ptrdiff_t>(end));
    const auto part = influence::directionalDerivatives(problem, direction, chunk, options);
    scores.insert(scores.end(), part.begin(), part.end());
    if (after_chunk) after_chunk(c + 1, chunks);
  }
  return scores;
}

}  // namespace

TaskSolution InfluenceEngine::solveTask(const std::string& task,
                                        const std::vector<size_t>& validation,
                                        const LissaParams& settings, uint64_t seed) const {
  return solveTasks({{task, validation}}, settings, seed).front();
}

std::vector<TaskSolution> InfluenceEngine::solveTasks(const std::vector<TaskValidation>& tasks,
                                                      const LissaParams& settings,
                                                      uint64_t seed) const {
  std::vector<at::Tensor> g_vals;
  for (const auto& t : tasks) {
    if (t.validation.empty()) {
      throw std::invalid_argument("task '" + t.task +
                                  "' has no validation samples: s_val needs them");
    }
    const std::vector<int64_t> val(t.validation.begin(), t.validation.end());
    g_vals.push_back(influence::meanLossGradient(impl_->problem, val));
  }
  const auto solved =
      influence::lissaInverseHvps(impl_->problem, g_vals, impl_->train, withSeed(settings, seed));
  std::vector<TaskSolution> out;
  for (size_t t = 0; t < tasks.size(); ++t) {
    const auto& lissa = solved[t];
    TaskSolution solution;
    solution.task = tasks[t].task;
    const auto s_val = lissa.solution.detach().to(at::kFloat).contiguous();
    solution.s_val.assign(s_val.data_ptr<float>(), s_val.data_ptr<float>() + s_val.numel());
    solution.validation_samples = tasks[t].validation.size();
    solution.scale = lissa.scale;
    solution.damping = lissa.damping;
    solution.effective_damping = lissa.effective_damping;
    solution.lambda_max = lissa.lambda_max;
    if (!lissa.residuals.empty() && !lissa.residuals.back().empty()) {
      solution.final_residual = lissa.residuals.back().back();
    }
    solution.seconds = lissa.seconds;
    out.push_back(std::move(solution));
  }
  return out;
}

std::vector<double> InfluenceEngine::score(const std::vector<uint32_t>& samples,
                                           const std::vector<float>& s_val, uint32_t chunk_size,
                                           const ChunkCallback& after_chunk) const {
  influence::ScoringOptions options;
  options.chunk_size = chunk_size;
  return score(samples, s_val, options, after_chunk);
}

std::vector<double> InfluenceEngine::score(const std::vector<uint32_t>& samples,
                                           const std::vector<float>& s_val,
                                           const ScoringOptions& options,
                                           const ChunkCallback& after_chunk) const {
  const auto direction = directionTensor(s_val, parameterCount(),
                                         impl_->problem.params.front().scalar_type(), "s_val");
  const std::vector<int64_t> indices(samples.begin(), samples.end());
  return chunkedDerivatives(impl_->problem, direction, indices, options, after_chunk);
}

std::vector<float> InfluenceEngine::meanGradient(const std::vector<size_t>& samples) const {
  if (samples.empty()) throw std::invalid_argument("meanGradient needs at least one sample");
  for (size_t i : samples) {
    if (i >= impl_->dataset.samples.size()) {
      throw std::invalid_argument("sample index " + std::to_string(i) + " is out of range (" +
                                  std::to_string(impl_->dataset.samples.size()) + " samples)");
    }
  }
  const std::vector<int64_t> indices(samples.begin(), samples.end());
  const auto g = influence::meanLossGradient(impl_->problem, indices).to(at::kFloat).contiguous();
  return std::vector<float>(g.data_ptr<float>(), g.data_ptr<float>() + g.numel());
}

std::vector<double> InfluenceEngine::scoreSamples(const std::vector<Sample>& samples,
                                                  const std::vector<float>& direction,
                                                  uint32_t chunk_size) const {
  const auto d = directionTensor(direction, parameterCount(),
                                 impl_->problem.params.front().scalar_type(), "direction");
  Dataset extra;
  extra.samples = samples;
  extra.state_names = impl_->dataset.state_names;
  extra.action_names = impl_->dataset.action_names;
  extra.control_rate_hz = impl_->dataset.control_rate_hz;
  const auto problem = makePolicyProblem(impl_->model, extra);
  std::vector<int64_t> indices(samples.size());
  for (size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<int64_t>(i);
  influence::ScoringOptions options;
  options.chunk_size = chunk_size;
  return chunkedDerivatives(problem, d, indices, options, {});
}

}  // namespace ftncfm::influence
