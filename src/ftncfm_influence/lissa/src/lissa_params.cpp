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

}  // namespace ftncfm::influence
