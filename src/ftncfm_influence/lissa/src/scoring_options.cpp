#include "ftncfm_influence/scoring_options.h"

#include <cmath>
#include <stdexcept>

namespace ftncfm::influence {

const char* scoringMethodName(ScoringMethod method) {
  switch (method) {
    case ScoringMethod::kExact:
      return "exact";
    case ScoringMethod::kForward:
      return "forward";
    case ScoringMethod::kCentralDifference:
      return "central_difference";
  }
  return "unknown";
}

ScoringMethod scoringMethodFromName(const std::string& name) {
  for (auto method :
       {ScoringMethod::kExact, ScoringMethod::kForward, ScoringMethod::kCentralDifference}) {
    if (name == scoringMethodName(method)) return method;
  }
  throw std::invalid_argument("scoring method '" + name +
                              "' is not one of exact, forward, central_difference");
}

void validateScoringOptions(const ScoringOptions& options) {
  if (options.chunk_size <= 0) throw std::invalid_argument("ScoringOptions.chunk_size must be > 0");
  if (!(options.relative_step > 0.0) || !std::isfinite(options.relative_step)) {
    throw std::invalid_argument("ScoringOptions.relative_step must be a positive finite number");
  }
}

}  // namespace ftncfm::influence
