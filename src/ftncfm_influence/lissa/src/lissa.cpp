#include "ftncfm_influence/lissa.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "torch_lite.h"

namespace ftncfm::influence {
namespace {

constexpr double kRoundoffFloor = 1e3;                        // x machine epsilon x ||h_j||
constexpr uint64_t kPowerSeedOffset = 0x9E3779B97F4A7C15ULL;  // decorrelates the two seed uses

void checkParams(const LissaParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("LissaParams." + what); };
  if (p.depth <= 0) fail("depth must be > 0");
  if (!(p.damping >= 0.0 && p.damping < 1.0)) fail("damping must be in [0, 1)");
  if (p.minibatch_size <= 0) fail("minibatch_size must be > 0");
  if (p.repeats <= 0) fail("repeats must be > 0");
  if (!(p.scale >= 0.0) || !std::isfinite(p.scale)) fail("scale must be >= 0 (0 = auto)");
  if (!(p.scale_margin > 1.0)) fail("scale_margin must be > 1 (the scale must exceed lambda_max)");
  if (p.power_iterations <= 0) fail("power_iterations must be > 0");
  if (p.power_batch_size <= 0) fail("power_batch_size must be > 0");
  if (!(p.indefinite_margin >= 1.0)) fail("indefinite_margin must be >= 1");
  if (!(p.divergence_factor > 1.0)) fail("divergence_factor must be > 1");
  if (p.divergence_patience <= 0) fail("divergence_patience must be > 0");
  if (!(p.jvp_relative_step > 0.0 && p.jvp_relative_step < 1.0))
    fail("jvp_relative_step must be in (0, 1)");
}

// k distinct elements of pool (all of it, in order, when k >= its size): a partial Fisher-Yates
// shuffle, so the draw depends only on the seed stream.
std::vector<int64_t> draw_minibatch(std::vector<int64_t>& pool, int64_t k, std::mt19937_64& rng) {
  const auto n = static_cast<int64_t>(pool.size());
  if (k >= n) return pool;
  for (int64_t i = 0; i < k; ++i) {
    std::uniform_int_distribution<int64_t> pick(i, n - 1);
    std::swap(pool[static_cast<size_t>(i)], pool[static_cast<size_t>(pick(rng))]);
  }
  return std::vector<int64_t>(pool.begin(), pool.begin() + k);
}

std::vector<int64_t> training_pool(const RegressionProblem& problem,
                                   const std::vector<int64_t>& train_indices) {
  auto pool = train_indices.empty() ? allIndices(problem.size) : train_indices;
  for (auto i : pool) {
    if (i < 0 || i >= problem.size) {
      throw std::invalid_argument("lissa: train index " + std::to_string(i) + " outside [0, " +
                                  std::to_string(problem.size) + ")");
    }
  }
  return pool;
}

std::string describe(const LissaResult& r) {
  std::ostringstream s;
  s << "scale s=" << r.scale << ", damping d=" << r.damping
    << ", effective damping d*s=" << r.effective_damping << ", lambda_max~" << r.lambda_max;
  return s.str();
}

}  // namespace

LissaResult resolveLissaScale(const RegressionProblem& problem,
                              const std::vector<int64_t>& train_indices,
                              const LissaParams& params) {
  validateProblem(problem);
  checkParams(params);
  LissaResult r;
  r.lambda_max = r.lambda_min = std::numeric_limits<double>::quiet_NaN();
  r.damping = params.damping;
  const bool exact = params.hessian == HessianKind::kExact;
  const bool need_max = params.scale == 0.0;
  const bool need_min = exact && params.raise_damping_for_indefinite;
  if (need_max || need_min) {
    auto pool = training_pool(problem, train_indices);
    std::mt19937_64 rng(params.seed ^ kPowerSeedOffset);
    auto probe = indexTensor(draw_minibatch(pool, params.power_batch_size, rng));
    const uint64_t seed = params.seed ^ kPowerSeedOffset;
    // The scale decides the effective damping d * s, hence which system is solved: it is
    // estimated with forward-mode J v (a kind alone) whatever the recursion's JVP, so a difference
    // JVP changes the recursion's products only (along the top eigenvector a difference step errs
    // most, and an unconverged power iteration amplified that into a 7 % lower scale on a guide).
    if (exact) {
      auto spectrum =
          estimateSpectrum(problem, probe, params.hessian, params.power_iterations, seed);
      r.lambda_max = spectrum.lambda_max;
      r.lambda_min = spectrum.lambda_min;
    } else {
      r.lambda_max =
          powerIteration(problem, probe, params.hessian, params.power_iterations, seed).eigenvalue;
    }
  }
  if (need_max) {
    if (!(r.lambda_max > 0.0)) {
      throw std::invalid_argument(
          "lissa: estimated lambda_max(H) = " + std::to_string(r.lambda_max) +
          " is not positive: the Hessian vanishes on the probe batch; give "
          "LissaParams.scale explicitly");
    }
    r.scale = params.scale_margin * r.lambda_max;
  } else {
    r.scale = params.scale;
  }
  if (need_min && r.lambda_min < 0.0) {
    // The recursion's iteration matrix has eigenvalues 1 - d - lambda/s: it converges only while
    // lambda + d s > 0 for every lambda of H.
    const double required = params.indefinite_margin * -r.lambda_min;
    if (r.damping * r.scale < required) {
      r.damping = required / r.scale;
      if (r.damping >= 1.0) {
        throw std::invalid_argument(
            "lissa: exact Hessian has lambda_min~" + std::to_string(r.lambda_min) +
            "; the damping it needs (d*s >= " + std::to_string(required) +
            ") is >= s: increase LissaParams.scale or use the Gauss-Newton Hessian");
      }
    }
  }
  r.effective_damping = r.damping * r.scale;
  return r;
}

std::vector<LissaResult> lissaInverseHvps(const RegressionProblem& problem,
                                          const std::vector<at::Tensor>& vs,
                                          const std::vector<int64_t>& train_indices,
                                          const LissaParams& params) {
  const auto start = std::chrono::steady_clock::now();
  validateProblem(problem);
  if (vs.empty()) throw std::invalid_argument("lissa: no vectors to solve for");
  // "v" alone when there is one vector, so single-task messages read as before.
  auto name = [&vs](size_t t) {
    return vs.size() == 1 ? std::string("v") : "vector " + std::to_string(t) + " of v";
  };
  for (size_t t = 0; t < vs.size(); ++t) {
    const auto& v = vs[t];
    if (!v.defined() || v.dim() != 1 || v.numel() != parameterCount(problem)) {
      throw std::invalid_argument("lissa: " + name(t) + " must be a flat vector of " +
                                  std::to_string(parameterCount(problem)) + " entries");
    }
    if (!at::isfinite(v).all().item<bool>()) {
      throw NonFiniteError("lissa: the input " + name(t) +
                           " (g_val) contains NaN/Inf: check the model outputs and the targets "
                           "of the validation samples");
    }
  }
  const auto scale_start = std::chrono::steady_clock::now();
  LissaResult resolved = resolveLissaScale(problem, train_indices, params);
  resolved.scale_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - scale_start).count();
  std::vector<LissaResult> results(vs.size(), resolved);
  auto pool = training_pool(problem, train_indices);
  std::mt19937_64 rng(params.seed);
  std::vector<at::Tensor> vd, sums(vs.size());
  for (const auto& v : vs) vd.push_back(v.detach());
  const double keep = 1.0 - resolved.damping;
  const HessianProduct product = hessianProductOf(params);
  for (int64_t rep = 0; rep < params.repeats; ++rep) {
    std::vector<at::Tensor> h;
    for (const auto& v : vd) h.push_back(v.clone());
    std::vector<std::vector<double>> residuals(vs.size());
    std::vector<double> running_min(vs.size(), std::numeric_limits<double>::infinity());
    std::vector<int64_t> growing(vs.size(), 0);
    for (int64_t j = 1; j <= params.depth; ++j) {
      // One minibatch for every vector: one forward graph serves all their products.
      auto batch = indexTensor(draw_minibatch(pool, params.minibatch_size, rng));
      const auto products = hessianVectorProducts(problem, batch, h, product);
      for (size_t t = 0; t < vs.size(); ++t) {
        LissaResult& r = results[t];
        // Every product is detached: no graph survives a step.
        auto next = vd[t] + keep * h[t] - products[t] / r.scale;
        const double residual = (next - h[t]).norm().item<double>();
        residuals[t].push_back(residual);
        // h is finite (checked at the last step, v at the start), so any NaN/Inf in next makes
        // the residual's norm non-finite: that one scalar stands for a scan of next.
        if (!std::isfinite(residual)) {
          r.residuals.push_back(residuals[t]);
          throw NonFiniteError("lissa: NaN/Inf at step " + std::to_string(j) + " of repeat " +
                               std::to_string(rep) + (vs.size() == 1 ? "" : " for " + name(t)) +
                               " (" + describe(r) +
                               "); if the data is finite, the recursion overflowed: increase the "
                               "scale s or the damping d");
        }
        // Residuals at round-off level (a converged recursion) jitter by orders of magnitude:
        // they are not growth, so the running minimum is floored there.
        const double epsilon = vd[t].scalar_type() == at::kDouble ? 2.2e-16 : 1.2e-7;
        const double roundoff = kRoundoffFloor * epsilon * next.norm().item<double>();
        const double reference = std::max(running_min[t], roundoff);
        growing[t] = residual > params.divergence_factor * reference ? growing[t] + 1 : 0;
        running_min[t] = std::min(running_min[t], residual);
        if (growing[t] >= params.divergence_patience) {
          r.residuals.push_back(residuals[t]);
          std::ostringstream msg;
          msg << "lissa diverged at step " << j << " of repeat " << rep
              << (vs.size() == 1 ? "" : " for " + name(t))
              << ": residual ||h_j - h_j-1|| = " << residual << " exceeded "
              << params.divergence_factor << " x its running minimum " << running_min[t] << " for "
              << params.divergence_patience << " consecutive steps (" << describe(r)
              << "). Increase the scale s (it must exceed lambda_max of the "
              << "minibatch Hessian) or the damping d (d*s must exceed |lambda_min| for an "
              << "indefinite Hessian)";
          throw DivergenceError(msg.str());
        }
        h[t] = next;
      }
    }
    for (size_t t = 0; t < vs.size(); ++t) {
      results[t].residuals.push_back(std::move(residuals[t]));
      sums[t] = sums[t].defined() ? sums[t] + h[t] : h[t];
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (size_t t = 0; t < vs.size(); ++t) {
    results[t].solution = sums[t] / (results[t].scale * static_cast<double>(params.repeats));
    results[t].seconds = seconds;
  }
  return results;
}

LissaResult lissaInverseHvp(const RegressionProblem& problem, const at::Tensor& v,
                            const std::vector<int64_t>& train_indices, const LissaParams& params) {
  return lissaInverseHvps(problem, {v}, train_indices, params).front();
}

}  // namespace ftncfm::influence
