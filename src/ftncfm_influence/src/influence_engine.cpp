#include "ftncfm_influence/influence_engine.h"

#include <ATen/ATen.h>

#include <cstring>
#include <stdexcept>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/policy_model.h"
#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/lissa.h"
#include "ftncfm_influence/policy_problem.h"

namespace ftncfm {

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

influence::LissaParams toLissaParams(const LissaSettings& s, uint64_t seed) {
  influence::LissaParams p;
  p.depth = s.depth;
  p.damping = s.damping;
  p.minibatch_size = s.minibatch_size;
  p.repeats = s.repeats;
  p.scale = s.scale;
  p.scale_margin = s.scale_margin;
  p.power_iterations = s.power_iterations;
  p.power_batch_size = s.power_batch_size;
  if (s.hessian == "gauss_newton") {
    p.hessian = influence::HessianKind::kGaussNewton;
  } else if (s.hessian == "exact") {
    p.hessian = influence::HessianKind::kExact;
  } else {
    throw std::invalid_argument("lissa hessian must be 'gauss_newton' or 'exact', not '" +
                                s.hessian + "'");
  }
  p.seed = seed;
  return p;
}

}  // namespace

TaskSolution InfluenceEngine::solveTask(const std::string& task,
                                        const std::vector<size_t>& validation,
                                        const LissaSettings& settings, uint64_t seed) const {
  if (validation.empty()) {
    throw std::invalid_argument("task '" + task + "' has no validation samples: s_val needs them");
  }
  const std::vector<int64_t> val(validation.begin(), validation.end());
  const auto g_val = influence::mean_loss_gradient(impl_->problem, val);
  const auto lissa = influence::lissa_inverse_hvp(impl_->problem, g_val, impl_->train,
                                                  toLissaParams(settings, seed));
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
    const auto part = influence::directional_derivatives(impl_->problem, direction, chunk, options);
    scores.insert(scores.end(), part.begin(), part.end());
    if (after_chunk) after_chunk(c + 1, chunks);
  }
  return scores;
}

}  // namespace ftncfm
