// Uniformly random actions in the action space (the chance-level baseline), seeded.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_sim/seeded_random.h"
#include "ftncfm_core/policy.h"

namespace ftncfm {
namespace sim {

class RandomPolicy : public Policy {
 public:
  explicit RandomPolicy(uint64_t seed) : rng_(seed, "random_policy") {}
  std::vector<float> act(const Observation& obs) override;
  std::string name() const override { return "random"; }

 private:
  SeededRandom rng_;
};

}  // namespace sim
}  // namespace ftncfm
