// Parameters moved to theta + t u and put back bit for bit, for the difference quotients of
// scoring (ScoringMethod::kCentralDifference) and of the Gauss-Newton product (GaussNewtonJvp).
// Private to this library's sources.
#pragma once

#include <vector>

#include "ftncfm_influence/regression_problem.h"
#include "torch_lite.h"

namespace ftncfm::influence {

// problem.params moved to theta + t u by moveTo(u, t), theta restored (a copy, not t = 0) on
// exit. One shift serves any number of directions: theta is saved (and its norm taken) once.
class ParameterShift {
 public:
  explicit ParameterShift(const RegressionProblem& problem)
      : params_(problem.params),
        theta_(flatten(problem.params).detach().clone()),
        theta_norm_(theta_.to(at::kDouble).norm().item<double>()) {}
  ~ParameterShift() { load(theta_); }
  ParameterShift(const ParameterShift&) = delete;
  ParameterShift& operator=(const ParameterShift&) = delete;
  void moveTo(const at::Tensor& u, double t) {
    load(theta_ + t * u.detach().to(theta_.scalar_type()));
  }
  // h with h ||u|| = relative_step x ||theta||: the step moves the parameters by a fixed fraction
  // of their scale whatever the length of u (||theta|| = 0: a unit scale). u must not be zero.
  double step(const at::Tensor& u, double relative_step) const {
    const double u_norm = u.detach().to(at::kDouble).norm().item<double>();
    return relative_step * (theta_norm_ > 0.0 ? theta_norm_ : 1.0) / u_norm;
  }

 private:
  void load(const at::Tensor& flat) {
    at::NoGradGuard no_grad;
    const auto parts = unflatten(flat, params_);
    for (size_t i = 0; i < parts.size(); ++i) params_[i].copy_(parts[i]);
  }
  std::vector<at::Tensor> params_;
  at::Tensor theta_;
  double theta_norm_;
};

}  // namespace ftncfm::influence
