#include "ftncfm_influence/influence_engine.h"

#include <ATen/ATen.h>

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

}  // namespace

TaskSolution InfluenceEngine::solveTask(const std::string& task,
                                        const std::vector<size_t>& validation,
                                        const LissaParams& settings, uint64_t seed) const {
  if (validation.empty()) {
    throw std::invalid_argument("task '" + task + "' has no validation samples: s_val needs them");
  }
  const std::vector<int64_t> val(validation.begin(), validation.end());
  const auto g_val = influence::meanLossGradient(impl_->problem, val);
  const auto lissa =
      influence::lissaInverseHvp(impl_->problem, g_val, impl_->train, withSeed(settings, seed));
  TaskSolution out;
  out.task = task;
  const auto s_val = lissa.solution.detach().to(at::kFloat).contiguous();
  out.s_val.assign(s_val.data_ptr<float>(), s_val.data_ptr<float>() + s_val.numel());
  out.validation_samples = validation.size();
  out.scale = lissa.scale;
  out.damping = lissa.damping;
  out.effective_damping = lissa.effective_damping;
  out.lambda_max = lissa.lambda_max;
  if (!lissa.residuals.empty() && !lissa.residuals.back().empty()) {
    out.final_residual = lissa.residuals.back().back();
  }
  out.seconds = lissa.seconds;
  return out;
}

std::vector<double> InfluenceEngine::score(const std::vector<uint32_t>& samples,
                                           const std::vector<float>& s_val, uint32_t chunk_size,
                                           const ChunkCallback& after_chunk) const {
  if (chunk_size == 0) throw std::invalid_argument("chunk_size must be positive");
  if (s_val.size() != parameterCount()) {
    throw std::invalid_argument("s_val has " + std::to_string(s_val.size()) +
                                " entries, the model has " + std::to_string(parameterCount()) +
                                " parameters");
  }
  const auto dtype = impl_->problem.params.front().scalar_type();
  auto direction = at::empty({static_cast<int64_t>(s_val.size())}, at::kFloat);
  std::memcpy(direction.data_ptr<float>(), s_val.data(), s_val.size() * sizeof(float));
  direction = direction.to(dtype);

  std::vector<double> scores;
  scores.reserve(samples.size());
  const size_t chunks = (samples.size() + chunk_size - 1) / chunk_size;
  influence::ScoringOptions options;
  options.chunk_size = chunk_size;
  for (size_t c = 0; c < chunks; ++c) {
    const size_t begin = c * chunk_size;
    const size_t end = std::min(samples.size(), begin + chunk_size);
    const std::vector<int64_t> chunk(samples.begin() + static_cast<std::ptrdiff_t>(begin),
                                     samples.begin() + static_cast<std::ptrdiff_t>(end));
    const auto part = influence::directionalDerivatives(impl_->problem, direction, chunk, options);
    scores.insert(scores.end(), part.begin(), part.end());
    if (after_chunk) after_chunk(c + 1, chunks);
  }
  return scores;
}

}  // namespace ftncfm::influence
