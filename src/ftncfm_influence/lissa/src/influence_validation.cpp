#include "ftncfm_influence/influence_validation.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/rank_statistics.h"
#include "ftncfm_influence/reference_solvers.h"
#include "torch_lite.h"

namespace ftncfm::influence {
namespace {

std::vector<double> to_vector(const at::Tensor& t) {
  auto d = t.to(at::kDouble).contiguous();
  return std::vector<double>(d.data_ptr<double>(), d.data_ptr<double>() + d.numel());
}

at::Tensor exact_damped_solve(const RegressionProblem& problem, const std::vector<int64_t>& train,
                              HessianKind kind, double damping, const at::Tensor& v) {
  auto h = explicit_hessian(problem, train, kind);
  auto a = h + damping * at::eye(h.size(0), at::kDouble);
  return at::linalg_solve(a, v.to(at::kDouble).unsqueeze(1)).squeeze(1);
}

SyntheticProblem trained(SyntheticProblem s, uint64_t seed) {
  AdamSpec adam;
  adam.steps = 300;
  adam.seed = seed;
  train_adam(s.problem, s.train, adam);
  return s;
}

}  // namespace

double lissa_exact_cosine(const SyntheticProblem& s, HessianKind kind, int64_t depth) {
  LissaParams p;
  p.hessian = kind;
  p.depth = depth;
  p.minibatch_size = static_cast<int64_t>(s.train.size());
  auto v = mean_loss_gradient(s.problem, s.validation);
  auto r = lissa_inverse_hvp(s.problem, v, s.train, p);
  auto exact = exact_damped_solve(s.problem, s.train, kind, r.effective_damping, v);
  return cosine_similarity(to_vector(r.solution), to_vector(exact));
}

double score_exact_pearson(const SyntheticProblem& s, const LissaParams& params) {
  auto v = mean_loss_gradient(s.problem, s.validation);
  auto r = lissa_inverse_hvp(s.problem, v, s.train, params);
  auto scores = directional_derivatives(s.problem, r.solution, s.train);
  auto exact_s = exact_damped_solve(s.problem, s.train, params.hessian, r.effective_damping, v);
  auto exact_scores = per_sample_gradients(s.problem, s.train).to(at::kDouble).mv(exact_s);
  return pearson_correlation(scores, to_vector(exact_scores));
}

double ridge_loo_spearman(const SyntheticProblem& ridge, const LissaParams& params) {
  auto v = mean_loss_gradient(ridge.problem, ridge.validation);
  auto r = lissa_inverse_hvp(ridge.problem, v, ridge.train, params);
  auto scores = directional_derivatives(ridge.problem, r.solution, ridge.train);
  const auto n = static_cast<int64_t>(ridge.train.size());
  auto val = index_tensor(ridge.validation);
  auto x_val = ridge.inputs.index_select(0, val).to(at::kDouble);
  auto y_val = ridge.targets.index_select(0, val).to(at::kDouble);
  auto val_loss = [&](const at::Tensor& w) {
    return (x_val.mm(w.t()) - y_val).pow(2).mean().item<double>();
  };
  const double base = val_loss(ridge_solution(ridge, -1, n));
  std::vector<double> loo_change;
  for (int64_t i = 0; i < n; ++i)
    loo_change.push_back(val_loss(ridge_solution(ridge, i, n)) - base);
  return spearman_correlation(scores, loo_change);
}

SmallModelChecks run_small_model_checks(uint64_t seed) {
  MlpSpec mlp_spec;
  mlp_spec.seed = seed;
  ConvMlpSpec conv_spec;
  conv_spec.seed = seed;
  const auto mlp = trained(make_mlp_problem(mlp_spec), seed);
  const auto conv = trained(make_conv_mlp_problem(conv_spec), seed);
  SmallModelChecks c;
  constexpr int64_t kDepth = 1500;
  c.lissa_cosine_exact = std::min(lissa_exact_cosine(mlp, HessianKind::kGaussNewton, kDepth),
                                  lissa_exact_cosine(conv, HessianKind::kGaussNewton, kDepth));
  c.lissa_cosine_exact_hessian = std::min(lissa_exact_cosine(mlp, HessianKind::kExact, kDepth),
                                          lissa_exact_cosine(conv, HessianKind::kExact, kDepth));
  LissaParams minibatch;
  minibatch.depth = 1000;
  minibatch.repeats = 4;
  minibatch.seed = seed;
  c.score_pearson_exact =
      std::min(score_exact_pearson(mlp, minibatch), score_exact_pearson(conv, minibatch));

  RidgeSpec ridge_spec;
  ridge_spec.seed = seed;
  LissaParams full_batch;
  full_batch.depth = 400;
  full_batch.damping = 1e-4;
  full_batch.minibatch_size = ridge_spec.train_samples;
  c.loo_spearman = ridge_loo_spearman(make_ridge_problem(ridge_spec), full_batch);
  return c;
}

ModelChecks run_model_checks(const RegressionProblem& problem, const std::vector<int64_t>& train,
                             const std::vector<int64_t>& validation,
                             const std::vector<int64_t>& scored, const LissaParams& params,
                             uint64_t second_seed, int64_t cg_max_iterations) {
  ModelChecks c;
  c.parameters = parameter_count(problem);
  c.train_samples = static_cast<int64_t>(train.size());
  c.scored_samples = static_cast<int64_t>(scored.size());
  auto v = mean_loss_gradient(problem, validation);
  auto first = lissa_inverse_hvp(problem, v, train, params);
  c.lissa_seconds = first.seconds;
  c.scale = first.scale;
  c.effective_damping = first.effective_damping;
  auto cg = conjugate_gradient(problem, train, v, params.hessian, first.effective_damping,
                               cg_max_iterations, 1e-5);
  c.cg_iterations = cg.iterations;
  c.cg_relative_residual = cg.relative_residual;
  c.j50_cosine_cg = cosine_similarity(to_vector(first.solution), to_vector(cg.solution));
  auto other_params = params;
  other_params.seed = second_seed;
  auto second = lissa_inverse_hvp(problem, v, train, other_params);
  c.seed_spearman = spearman_correlation(directional_derivatives(problem, first.solution, scored),
                                         directional_derivatives(problem, second.solution, scored));
  return c;
}

void write_validation_json(const std::string& path, const SmallModelChecks& small,
                           const ModelChecks& model, const std::string& notes,
                           const std::vector<std::pair<std::string, double>>& extra) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("write_validation_json: cannot write '" + path + "'");
  std::string escaped;
  for (char ch : notes) {
    if (ch == '"' || ch == '\\') escaped += '\\';
    escaped += ch;
  }
  out << std::setprecision(9) << "{\n"
      << "  \"lissa_cosine_exact\": " << small.lissa_cosine_exact << ",\n"
      << "  \"lissa_cosine_exact_hessian_option\": " << small.lissa_cosine_exact_hessian << ",\n"
      << "  \"score_pearson_exact\": " << small.score_pearson_exact << ",\n"
      << "  \"loo_spearman\": " << small.loo_spearman << ",\n"
      << "  \"j50_cosine_cg\": " << model.j50_cosine_cg << ",\n"
      << "  \"seed_spearman\": " << model.seed_spearman << ",\n";
  for (const auto& [key, value] : extra) out << "  \"" << key << "\": " << value << ",\n";
  out << "  \"model\": {\"parameters\": " << model.parameters
      << ", \"train_samples\": " << model.train_samples
      << ", \"scored_samples\": " << model.scored_samples
      << ", \"cg_iterations\": " << model.cg_iterations
      << ", \"cg_relative_residual\": " << model.cg_relative_residual
      << ", \"lissa_scale\": " << model.scale
      << ", \"lissa_effective_damping\": " << model.effective_damping
      << ", \"lissa_seconds\": " << model.lissa_seconds << "},\n"
      << "  \"notes\": \"" << escaped << "\"\n}\n";
  if (!out) throw std::runtime_error("write_validation_json: writing '" + path + "' failed");
}

}  // namespace ftncfm::influence
