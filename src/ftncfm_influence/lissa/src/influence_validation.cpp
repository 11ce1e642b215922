#include "ftncfm_influence/influence_validation.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <string>

#include "ftncfm_influence/influence_scores.h"
#include "ftncfm_influence/rank_statistics.h"
#include "ftncfm_influence/reference_solvers.h"
#include "torch_lite.h"

namespace ftncfm::influence {
namespace {

std::vector<double> toVector(const at::Tensor& t) {
  auto d = t.to(at::kDouble).contiguous();
  return std::vector<double>(d.data_ptr<double>(), d.data_ptr<double>() + d.numel());
}

at::Tensor exact_damped_solve(const RegressionProblem& problem, const std::vector<int64_t>& train,
                              HessianKind kind, double damping, const at::Tensor& v) {
  auto h = explicitHessian(problem, train, kind);
  auto a = h + damping * at::eye(h.size(0), at::kDouble);
  return at::linalg_solve(a, v.to(at::kDouble).unsqueeze(1)).squeeze(1);
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

SyntheticProblem trained(SyntheticProblem s, uint64_t seed) {
  AdamSpec adam;
  adam.steps = 300;
  adam.seed = seed;
  trainAdam(s.problem, s.train, adam);
  return s;
}

}  // namespace

double lissaExactCosine(const SyntheticProblem& s, HessianKind kind, int64_t depth) {
  LissaParams p;
  p.hessian = kind;
  p.depth = depth;
  p.minibatch_size = static_cast<int64_t>(s.train.size());
  auto v = meanLossGradient(s.problem, s.validation);
  auto r = lissaInverseHvp(s.problem, v, s.train, p);
  auto exact = exact_damped_solve(s.problem, s.train, kind, r.effective_damping, v);
  return cosineSimilarity(toVector(r.solution), toVector(exact));
}

double scoreExactPearson(const SyntheticProblem& s, const LissaParams& params) {
  auto v = meanLossGradient(s.problem, s.validation);
  auto r = lissaInverseHvp(s.problem, v, s.train, params);
  auto scores = directionalDerivatives(s.problem, r.solution, s.train);
  auto exact_s = exact_damped_solve(s.problem, s.train, params.hessian, r.effective_damping, v);
  auto exact_scores = perSampleGradients(s.problem, s.train).to(at::kDouble).mv(exact_s);
  return pearsonCorrelation(scores, toVector(exact_scores));
}

double ridgeLooSpearman(const SyntheticProblem& ridge, const LissaParams& params) {
  auto v = meanLossGradient(ridge.problem, ridge.validation);
  auto r = lissaInverseHvp(ridge.problem, v, ridge.train, params);
  auto scores = directionalDerivatives(ridge.problem, r.solution, ridge.train);
  const auto n = static_cast<int64_t>(ridge.train.size());
  auto val = indexTensor(ridge.validation);
  auto x_val = ridge.inputs.index_select(0, val).to(at::kDouble);
  auto y_val = ridge.targets.index_select(0, val).to(at::kDouble);
  auto val_loss = [&](const at::Tensor& w) {
    return (x_val.mm(w.t()) - y_val).pow(2).mean().item<double>();
  };
  const double base = val_loss(ridgeSolution(ridge, -1, n));
  std::vector<double> loo_change;
  for (int64_t i = 0; i < n; ++i) loo_change.push_back(val_loss(ridgeSolution(ridge, i, n)) - base);
  return spearmanCorrelation(scores, loo_change);
}

SmallModelChecks runSmallModelChecks(uint64_t seed) {
  MlpSpec mlp_spec;
  mlp_spec.seed = seed;
  ConvMlpSpec conv_spec;
  conv_spec.seed = seed;
  const auto mlp = trained(makeMlpProblem(mlp_spec), seed);
  const auto conv = trained(makeConvMlpProblem(conv_spec), seed);
  SmallModelChecks c;
  c.mlp_parameters = parameterCount(mlp.problem);
  c.conv_parameters = parameterCount(conv.problem);
  c.mlp_train_samples = static_cast<int64_t>(mlp.train.size());
  c.conv_train_samples = static_cast<int64_t>(conv.train.size());
  auto start = std::chrono::steady_clock::now();
  c.lissa_cosine_exact =
      std::min(lissaExactCosine(mlp, HessianKind::kGaussNewton, kExactCheckDepth),
               lissaExactCosine(conv, HessianKind::kGaussNewton, kExactCheckDepth));
  c.lissa_cosine_exact_hessian =
      std::min(lissaExactCosine(mlp, HessianKind::kExact, kExactCheckDepth),
               lissaExactCosine(conv, HessianKind::kExact, kExactCheckDepth));
  c.exact_seconds = secondsSince(start);
  LissaParams minibatch;
  minibatch.depth = kPearsonCheckDepth;
  minibatch.repeats = kPearsonCheckRepeats;
  minibatch.seed = seed;
  start = std::chrono::steady_clock::now();
  c.score_pearson_exact =
      std::min(scoreExactPearson(mlp, minibatch), scoreExactPearson(conv, minibatch));
  c.pearson_seconds = secondsSince(start);

  RidgeSpec ridge_spec;
  ridge_spec.seed = seed;
  LissaParams full_batch;
  full_batch.depth = kLooCheckDepth;
  full_batch.damping = kLooCheckDamping;
  full_batch.minibatch_size = ridge_spec.train_samples;
  const auto ridge = makeRidgeProblem(ridge_spec);
  c.ridge_parameters = parameterCount(ridge.problem);
  c.ridge_train_samples = static_cast<int64_t>(ridge.train.size());
  start = std::chrono::steady_clock::now();
  c.loo_spearman = ridgeLooSpearman(ridge, full_batch);
  c.loo_seconds = secondsSince(start);
  return c;
}

namespace {

LissaAgreement agreement(const RegressionProblem& problem, const at::Tensor& v,
                         const std::vector<int64_t>& train, const std::vector<int64_t>& scored,
                         const ModelCheckOptions& options, int64_t repeats,
                         const at::Tensor& cg_solution, LissaResult* first_run) {
  LissaAgreement a;
  a.repeats = repeats;
  auto params = options.lissa;
  params.repeats = repeats;
  auto first = lissaInverseHvp(problem, v, train, params);
  a.lissa_seconds = first.seconds;
  params.seed = options.second_seed;
  auto second = lissaInverseHvp(problem, v, train, params);
  ScoringOptions scoring;
  scoring.chunk_size = options.score_chunk_size;
  const auto start = std::chrono::steady_clock::now();
  const auto first_scores = directionalDerivatives(problem, first.solution, scored, scoring);
  a.scoring_seconds = secondsSince(start);
  a.seed_spearman = spearmanCorrelation(
      first_scores, directionalDerivatives(problem, second.solution, scored, scoring));
  if (cg_solution.defined()) {
    a.j50_cosine_cg = cosineSimilarity(toVector(first.solution), toVector(cg_solution));
  }
  if (first_run) *first_run = std::move(first);
  return a;
}

std::string describe(const LissaAgreement& a) {
  std::ostringstream out;
  out << "R=" << a.repeats << ": j50_cosine_cg " << a.j50_cosine_cg << ", seed_spearman "
      << a.seed_spearman << " (LiSSA " << a.lissa_seconds << " s, scoring " << a.scoring_seconds
      << " s)";
  return out.str();
}

}  // namespace

LissaAgreement lissaSeedAgreement(const RegressionProblem& problem,
                                  const std::vector<int64_t>& train,
                                  const std::vector<int64_t>& validation,
                                  const std::vector<int64_t>& scored,
                                  const ModelCheckOptions& options) {
  return agreement(problem, meanLossGradient(problem, validation), train, scored, options,
                   options.lissa.repeats, at::Tensor(), nullptr);
}

ModelChecks runModelChecks(const RegressionProblem& problem, const std::vector<int64_t>& train,
                           const std::vector<int64_t>& validation,
                           const std::vector<int64_t>& scored, const ModelCheckOptions& options,
                           const std::function<void(const std::string&)>& log) {
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  ModelChecks c;
  c.parameters = parameterCount(problem);
  c.train_samples = static_cast<int64_t>(train.size());
  c.validation_samples = static_cast<int64_t>(validation.size());
  c.scored_samples = static_cast<int64_t>(scored.size());
  const auto v = meanLossGradient(problem, validation);

  // The first LiSSA run fixes d s; CG then solves exactly that system.
  LissaResult first;
  c.defaults =
      agreement(problem, v, train, scored, options, options.lissa.repeats, at::Tensor(), &first);
  c.scale = first.scale;
  c.damping = first.damping;
  c.effective_damping = first.effective_damping;
  c.lambda_max = first.lambda_max;
  if (!first.residuals.empty() && !first.residuals.back().empty()) {
    c.lissa_final_residual = first.residuals.back().back();
  }
  say("LiSSA scale " + std::to_string(c.scale) + ", d*s " + std::to_string(c.effective_damping) +
      "; seed_spearman " + std::to_string(c.defaults.seed_spearman));
  const auto start = std::chrono::steady_clock::now();
  auto cg =
      conjugateGradient(problem, train, v, options.lissa.hessian, first.effective_damping,
                        options.cg_max_iterations, options.cg_tolerance, options.cg_chunk_size);
  c.cg_seconds = secondsSince(start);
  c.cg_iterations = cg.iterations;
  c.cg_relative_residual = cg.relative_residual;
  c.defaults.j50_cosine_cg = cosineSimilarity(toVector(first.solution), toVector(cg.solution));
  say("CG " + std::to_string(cg.iterations) + " iterations, residual " +
      std::to_string(cg.relative_residual) + " in " + std::to_string(c.cg_seconds) + " s; " +
      describe(c.defaults));
  for (int64_t repeats : options.extra_repeats) {
    // Same scale and damping as the system CG solved.
    auto fixed = options;
    fixed.lissa.scale = first.scale;
    fixed.lissa.damping = first.damping;
    c.extra.push_back(agreement(problem, v, train, scored, fixed, repeats, cg.solution, nullptr));
    say(describe(c.extra.back()));
  }
  return c;
}

}  // namespace ftncfm::influence
