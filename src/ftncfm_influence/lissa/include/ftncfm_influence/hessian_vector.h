// Hessian-vector products of the training objective, power iteration and Lanczos for its extreme
// eigenvalues (LiSSA's scale must exceed lambda_max; with the exact Hessian the damping must exceed
// |lambda_min|).
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

#include "ftncfm_influence/lissa_params.h"
#include "ftncfm_influence/regression_problem.h"

namespace ftncfm::influence {

// How a product is formed: which Hessian, and for Gauss-Newton how J v is taken.
struct HessianProduct {
  // A kind alone means J v by forward mode, the exact product (reference solvers, tests).
  HessianProduct(HessianKind hessian = HessianKind::kGaussNewton)  // NOLINT(runtime/explicit)
      : kind(hessian) {}
  HessianKind kind;
  GaussNewtonJvp jvp = GaussNewtonJvp::kForwardMode;
  double jvp_relative_step = 1e-5;  // difference JVPs only (LissaParams::jvp_relative_step)
};
HessianProduct hessianProductOf(const LissaParams& params);

// H v on the samples idx; v and the result are flat parameter vectors, the result is detached.
at::Tensor hessianVectorProduct(const RegressionProblem& problem, const at::Tensor& idx,
                                const at::Tensor& v, const HessianProduct& product);
// H v for every v of vs on the same samples: one forward graph serves every product. Each result is
// bitwise equal to hessianVectorProduct(problem, idx, v, product) (the same kernels on the same
// shapes: hessianVectorProduct is this with one vector).
std::vector<at::Tensor> hessianVectorProducts(const RegressionProblem& problem,
                                              const at::Tensor& idx,
                                              const std::vector<at::Tensor>& vs,
                                              const HessianProduct& product);

// The graph that H v is taken through on fixed samples: the outputs (Gauss-Newton) and, for the
// exact Hessian, the loss gradient built with create_graph. Built once and kept, it serves many
// products on the same samples (power iteration, Lanczos): each then costs one JVP and one
// backward instead of a new forward as well. Each product is bitwise equal to
// hessianVectorProduct(problem, idx, v, kind) (the same kernels on the same values). The
// parameters must not change while it lives (a difference JVP moves them: take it first).
class ProductGraph {
 public:
  ProductGraph(const RegressionProblem& problem, const at::Tensor& idx, HessianKind kind);
  // H v, detached. jv: J v for Gauss-Newton when the caller has it (a difference JVP);
  // undefined = forward mode. keep_graph = false frees the graph (the last product).
  at::Tensor apply(const at::Tensor& v, const at::Tensor& jv, bool keep_graph) const;
  const at::Tensor& outputs() const { return outputs_; }

 private:
  const RegressionProblem& problem_;
  at::Tensor idx_;
  HessianKind kind_;
  at::Tensor outputs_;
  std::vector<at::Tensor> loss_gradient_;
};

struct OutputsAndTangent {
  at::Tensor outputs;  // F = predict(idx), detached
  at::Tensor jv;       // [B, k]: J v, detached
};
// F and J v by forward-mode AD: one forward pass that carries v as the parameters' tangent, under
// no-grad (no graph is built). Same values as outputJacobianVectorProduct up to float rounding.
OutputsAndTangent forwardJacobianVectorProduct(const RegressionProblem& problem,
                                               const at::Tensor& idx, const at::Tensor& v);

// J v for each sample of a batch whose outputs F = predict(idx) are still attached to the graph:
// [B, k], by the double-backward trick (ScoringMethod::kExact) (J v = d/dw <J^T w, v>), never
// forming a per-sample gradient.
at::Tensor outputJacobianVectorProduct(const RegressionProblem& problem, const at::Tensor& outputs,
                                       const at::Tensor& v);

struct PowerIterationResult {
  double eigenvalue = 0.0;  // Rayleigh quotient of the dominant (largest-magnitude) eigenvalue
  int64_t iterations = 0;
  bool converged = false;
};

// Dominant eigenvalue of (H - shift I) on idx, from a seeded random start; stops when the Rayleigh
// quotient changes by less than tolerance (relative) or after max_iterations.
PowerIterationResult powerIteration(const RegressionProblem& problem, const at::Tensor& idx,
                                    HessianKind kind, int64_t max_iterations, uint64_t seed,
                                    double shift = 0.0, double tolerance = 1e-3);

struct SpectrumEstimate {
  double lambda_max = 0.0;
  double lambda_min = 0.0;
};

// lambda_max and lambda_min of H on idx from max_iterations Lanczos steps (Ritz values, which lie
// inside the spectrum). Power iteration on the shifted operator H - lambda_max I finds lambda_min
// too, but when |lambda_min| << lambdaMax (a nearly trained net) its convergence ratio is about
// 1 - |lambda_min| / lambda_max: thousands of steps; Lanczos gets close in tens.
SpectrumEstimate estimateSpectrum(const RegressionProblem& problem, const at::Tensor& idx,
                                  HessianKind kind, int64_t max_iterations, uint64_t seed);

}  // namespace ftncfm::influence
