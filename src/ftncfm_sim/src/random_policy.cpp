#include "ftncfm_sim/random_policy.h"

#include "ftncfm_sim/sim_env.h"

namespace ftncfm {
namespace sim {

std::vector<float> RandomPolicy::act(const Observation& /*obs*/) {
  std::vector<float> a(kActionSize);
  for (int i = 0; i < 3; ++i) a[i] = static_cast<float>(rng_.uniform(-kMaxSpeed, kMaxSpeed));
  a[3] = static_cast<float>(rng_.uniform(-1.0, 1.0));
  return a;
}

}  // namespace sim
}  // namespace ftncfm
