// The policy interface: what closed-loop evaluation drives, whatever computes the action
// (a LibTorch network, a scripted expert with privileged state, a random baseline).
#pragma once

#include <string>
#include <vector>

#include "ftncfm_core/sample.h"

namespace ftncfm {

class Policy {
 public:
  virtual ~Policy() = default;
  // Called before every episode; the instruction is also in every Observation.
  virtual void reset(const std::string& /*instruction*/) {}
  // The action for this step, in the benchmark's action space (see docs/benchmark.md).
  virtual std::vector<float> act(const Observation& obs) = 0;
  virtual std::string name() const = 0;
};

}  // namespace ftncfm
