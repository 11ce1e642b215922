// The LiSSA parameters as plain data (no tensors), so the job, the nodes and their JSON share the
// one struct the solver takes (docs/algorithm.md, Stage 1).
#pragma once

#include <cstdint>
#include <string>

namespace ftncfm::influence {

enum class HessianKind {
  kGaussNewton,  // (2/(B k)) J^T J + l2 I: positive semi-definite, the default
  kExact,        // full Hessian by double backward: indefinite on an under-trained network
};

const char* hessianKindName(HessianKind kind);             // "gauss_newton" | "exact"
HessianKind hessianKindFromName(const std::string& name);  // throws std::invalid_argument

// How the Gauss-Newton product J^T (c J v) gets J v (the J^T side is always one backward pass
// through the minibatch's forward graph, which every vector of a step shares).
enum class GaussNewtonJvp {
  kForwardMode,        // forward-mode AD: exact to float rounding (the default)
  kForwardDifference,  // (f(theta + h v) - f(theta)) / h: one plain forward pass per vector
  kCentralDifference,  // (f(theta + h v) - f(theta - h v)) / 2h: two, error O(h^2)
};
const char* gaussNewtonJvpName(GaussNewtonJvp jvp);  // "forward_mode" | "forward_difference" | ...
GaussNewtonJvp gaussNewtonJvpFromName(const std::string& name);  // throws std::invalid_argument

// h_0 = v;  h_j = v + (1 - d) h_{j-1} - H_j h_{j-1} / s;  result h_J / s, averaged over repeats.
// H_j is the Hessian on a fresh seeded minibatch. The fixed point is (H + d s I)^-1 v: the
// EFFECTIVE damping is d * s (in units of the Hessian's eigenvalues), not d.
struct LissaParams {
  int64_t depth = 50;              // J, recursion steps per repeat
  double damping = 0.01;           // d, dimensionless; effective damping = d * s
  int64_t minibatch_size = 32;     // samples per H_j; >= training set size means full-batch H
  int64_t repeats = 1;             // R, independent recursions averaged
  double scale = 0.0;              // s; 0 = auto: scale_margin * lambda_max(H)
  double scale_margin = 1.5;       // auto scale: minibatch H_j may exceed the full-batch lambda_max
  int64_t power_iterations = 20;   // max power-iteration steps per eigenvalue estimate
  int64_t power_batch_size = 256;  // samples of the Hessian that power iteration probes
  HessianKind hessian = HessianKind::kGaussNewton;
  // Gauss-Newton only, the recursion's products only: the scale is estimated by forward mode.
  GaussNewtonJvp gauss_newton_jvp = GaussNewtonJvp::kForwardMode;
  // Difference JVPs: the step h moves theta by this fraction of ||theta|| (h ||v|| = it x
  // ||theta||)
  double jvp_relative_step = 1e-5;
  // Exact Hessian only: raise d so that d * s >= indefinite_margin * |lambda_min| when lambda_min <
  // 0 (else the recursion diverges); false throws instead.
  bool raise_damping_for_indefinite = true;
  double indefinite_margin = 1.5;
  double divergence_factor = 10.0;  // divergence: residual > factor * running minimum ...
  int64_t divergence_patience = 5;  // ... for this many consecutive steps
  uint64_t seed = 0;
};

}  // namespace ftncfm::influence
