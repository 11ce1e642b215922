// The comparisons behind docs/results/influence_validation.json, callable as a library so the lead
// can rerun the model checks on the real guide model (wrap it in a RegressionProblem).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ftncfm_influence/lissa.h"
#include "ftncfm_influence/regression_problem.h"
#include "ftncfm_influence/synthetic_problems.h"

namespace ftncfm::influence {

// Cosine between deep full-batch LiSSA (depth steps) and the explicit solve of (H + d s I) x =
// g_val.
double lissa_exact_cosine(const SyntheticProblem& s, HessianKind kind, int64_t depth);
// Pearson between Score_base from minibatch LiSSA (params) and explicit g_val^T (H + d s I)^-1 g_i
// with per-sample gradients.
double score_exact_pearson(const SyntheticProblem& s, const LissaParams& params);
// Spearman between Score_base on a ridge problem and the change of validation loss when each
// training sample is left out and the model refit exactly (positive Score = helpful = removing it
// raises the validation loss by about Score / N).
double ridge_loo_spearman(const SyntheticProblem& ridge, const LissaParams& params);

// On models small enough to form H (tanh MLP, 242 params; conv+MLP, 578 params) and on ridge
// regression; each figure is the worse of the two nets where both are run.
struct SmallModelChecks {
  double lissa_cosine_exact = 0.0;          // deep full-batch GN LiSSA vs (H + d s I)^-1 v
  double lissa_cosine_exact_hessian = 0.0;  // same with the exact (indefinite) Hessian option
  double score_pearson_exact = 0.0;  // Score_base (minibatch LiSSA) vs explicit g_val^T H^-1 g_i
  double loo_spearman = 0.0;         // ridge: Score_base vs leave-one-out retraining
};
SmallModelChecks run_small_model_checks(uint64_t seed);

// On any model: LiSSA with params (the defaults: J = 50) against a conjugate-gradient solve of the
// same damped system on the full training set, and Score_base agreement across two LiSSA seeds.
struct ModelChecks {
  double j50_cosine_cg = 0.0;
  double seed_spearman = 0.0;
  int64_t cg_iterations = 0;
  double cg_relative_residual = 0.0;
  double lissa_seconds = 0.0;
  double scale = 0.0;
  double effective_damping = 0.0;
  int64_t parameters = 0;
  int64_t train_samples = 0;
  int64_t scored_samples = 0;
};
ModelChecks run_model_checks(const RegressionProblem& problem, const std::vector<int64_t>& train,
                             const std::vector<int64_t>& validation,
                             const std::vector<int64_t>& scored, const LissaParams& params,
                             uint64_t second_seed, int64_t cg_max_iterations = 300);

// Writes the JSON (keys lissa_cosine_exact, score_pearson_exact, loo_spearman, j50_cosine_cg,
// seed_spearman, notes, plus diagnostics); throws std::runtime_error naming the file on failure.
// extra: further named figures (diagnostics) written as top-level keys.
void write_validation_json(const std::string& path, const SmallModelChecks& small,
                           const ModelChecks& model, const std::string& notes,
                           const std::vector<std::pair<std::string, double>>& extra = {});

}  // namespace ftncfm::influence
