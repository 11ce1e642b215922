#include "ftncfm_influence/lissa_params.h"

#include <stdexcept>

namespace ftncfm::influence {

const char* hessianKindName(HessianKind kind) {
  return kind == HessianKind::kExact ? "exact" : "gauss_newton";
}

HessianKind hessianKindFromName(const std::string& name) {
  if (name == "gauss_newton") return HessianKind::kGaussNewton;
  if (name == "exact") return HessianKind::kExact;
  throw std::invalid_argument("lissa hessian must be 'gauss_newton' or 'exact', not '" + name +
                              "'");
}

const char* gaussNewtonJvpName(GaussNewtonJvp jvp) {
  switch (jvp) {
    case GaussNewtonJvp::kForwardDifference:
      return "forward_difference";
    case GaussNewtonJvp::kCentralDifference:
      return "central_difference";
    case GaussNewtonJvp::kForwardMode:
      break;
  }
  return "forward_mode";
}

GaussNewtonJvp gaussNewtonJvpFromName(const std::string& name) {
  for (auto jvp : {GaussNewtonJvp::kForwardMode, GaussNewtonJvp::kForwardDifference,
                   GaussNewtonJvp::kCentralDifference}) {
    if (name == gaussNewtonJvpName(jvp)) return jvp;
  }
  throw std::invalid_argument(
      "lissa gauss_newton_jvp must be 'forward_mode', "
      "'forward_difference' or 'central_difference', not '" +
      name + "'");
}

}  // namespace ftncfm::influence
