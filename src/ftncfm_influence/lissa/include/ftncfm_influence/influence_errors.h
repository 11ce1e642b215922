// Errors of the influence computation that callers may want to tell apart from bad arguments
// (std::invalid_argument): both say what happened and suggest what to change.
#pragma once

#include <stdexcept>

namespace ftncfm::influence {

// NaN/Inf in an input (gradient, Hessian-vector product) or in the LiSSA recursion.
class NonFiniteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The LiSSA step residual kept growing: divergence_factor x its running minimum for
// divergence_patience consecutive steps.
class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ftncfm::influence
