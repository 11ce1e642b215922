// The comparisons behind docs/results/influence_validation.json: exact references on models small
// enough to form H, and LiSSA's agreement with conjugate gradient and across seeds on any model.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ftncfm_influence/lissa.h"
#include "ftncfm_influence/regression_problem.h"
#include "ftncfm_influence/synthetic_problems.h"

namespace ftncfm::influence {

// Cosine between deep full-batch LiSSA (depth steps) and the explicit solve of (H + d s I) x =
// g_val.
double lissaExactCosine(const SyntheticProblem& s, HessianKind kind, int64_t depth);
// Pearson between Score_base from minibatch LiSSA (params) and explicit g_val^T (H + d s I)^-1 g_i
// with per-sample gradients.
double scoreExactPearson(const SyntheticProblem& s, const LissaParams& params);
// Spearman between Score_base on a ridge problem and the change of validation loss when each
// training sample is left out and the model refit exactly (positive Score = helpful = removing it
// raises the validation loss by about Score / N).
double ridgeLooSpearman(const SyntheticProblem& ridge, const LissaParams& params);

// On models small enough to form H (tanh MLP, 242 params; conv+MLP, 578 params) and on ridge
// regression; each figure is the worse of the two nets where both are run.
struct SmallModelChecks {
  double lissa_cosine_exact = 0.0;          // deep full-batch GN LiSSA vs (H + d s I)^-1 v
  double lissa_cosine_exact_hessian = 0.0;  // same with the exact (indefinite) Hessian option
  double score_pearson_exact = 0.0;  // Score_base (minibatch LiSSA) vs explicit g_val^T H^-1 g_i
  double loo_spearman = 0.0;         // ridge: Score_base vs leave-one-out retraining
  // What they ran on, for the report.
  int64_t mlp_parameters = 0, conv_parameters = 0, ridge_parameters = 0;
  int64_t mlp_train_samples = 0, conv_train_samples = 0, ridge_train_samples = 0;
  double exact_seconds = 0.0, pearson_seconds = 0.0, loo_seconds = 0.0;
};
// Settings of the small checks (written next to their figures).
constexpr int64_t kExactCheckDepth = 1500;    // lissa_cosine_exact: full batch
constexpr int64_t kPearsonCheckDepth = 1000;  // score_pearson_exact: minibatch 32, R = 4
constexpr int64_t kPearsonCheckRepeats = 4;
constexpr int64_t kLooCheckDepth = 400;  // loo_spearman: full batch, d = 1e-4
constexpr double kLooCheckDamping = 1e-4;
SmallModelChecks runSmallModelChecks(uint64_t seed);

// On any model (the guide PolicyNet through the policy adapter, in influence_validation): LiSSA
// with options.lissa (the defaults: J = 50) against a conjugate-gradient solve of the same damped
// system (H + d s I) x = g_val with the full-batch H on train (d s from that LiSSA run), and the
// Spearman correlation of Score_base over scored between two LiSSA seeds.
struct ModelCheckOptions {
  LissaParams lissa;
  uint64_t second_seed = 1;
  std::vector<int64_t> extra_repeats;  // both figures again with R = each (CG solved once)
  int64_t cg_max_iterations = 300;
  double cg_tolerance = 1e-5;      // relative residual ||b - A x|| / ||b||
  int64_t cg_chunk_size = 256;     // full-batch HVPs in chunks of this many samples
  int64_t score_chunk_size = 256;  // directional_derivatives chunks
};
struct LissaAgreement {
  int64_t repeats = 1;
  double j50_cosine_cg = 0.0;    // cosine(LiSSA s_val, CG s_val)
  double seed_spearman = 0.0;    // Spearman(Score_base seed a, Score_base seed b)
  double lissa_seconds = 0.0;    // one s_val (of the first seed), incl. the scale estimate
  double scoring_seconds = 0.0;  // scoring all `scored` samples once
};
struct ModelChecks {
  LissaAgreement defaults;            // at options.lissa.repeats
  std::vector<LissaAgreement> extra;  // one per options.extra_repeats
  int64_t cg_iterations = 0;
  double cg_relative_residual = 0.0;
  double cg_seconds = 0.0;
  double scale = 0.0;
  double damping = 0.0;
  double effective_damping = 0.0;
  double lambda_max = 0.0;
  double lissa_final_residual = 0.0;  // ||h_J - h_{J-1}|| of the first run's last repeat
  int64_t parameters = 0;
  int64_t train_samples = 0;
  int64_t validation_samples = 0;
  int64_t scored_samples = 0;
};
// Only the seed agreement (no CG): R = options.lissa.repeats, seeds lissa.seed and second_seed.
LissaAgreement lissaSeedAgreement(const RegressionProblem& problem,
                                  const std::vector<int64_t>& train,
                                  const std::vector<int64_t>& validation,
                                  const std::vector<int64_t>& scored,
                                  const ModelCheckOptions& options);
// log (optional) receives one line per finished stage.
ModelChecks runModelChecks(const RegressionProblem& problem, const std::vector<int64_t>& train,
                           const std::vector<int64_t>& validation,
                           const std::vector<int64_t>& scored, const ModelCheckOptions& options,
                           const std::function<void(const std::string&)>& log = {});

}  // namespace ftncfm::influence
