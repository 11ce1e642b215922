// Reproducible randomness without global RNG state: every random draw of a run uses a generator
// seeded from (run seed, stream, index), so a resumed run draws exactly what the original drew.
#pragma once

#include <cstdint>

namespace ftncfm {
namespace distill {

// Streams of one run; each (stream, index) pair gets an independent 64-bit seed.
enum class SeedStream : uint64_t {
  kIteration = 1,       // index = iteration: noise for psi, real and synthetic minibatches
  kInit = 2,            // index = task: the synthetic set's initialization
  kPsiInit = 3,         // index = 0: psi's initial weights
  kPermuteWeights = 4,  // index = task: random_weights' permutation of p within the task
  kSelection = 5,       // index = task: the random baseline's subset of real samples
  kTask = 6,            // index = task: the run seed of an independently distilled task
};

// splitmix64 of the run seed, the stream and the index (the same function as ncfm_reference.py).
uint64_t deriveSeed(uint64_t seed, SeedStream stream, uint64_t index);

}  // namespace distill
}  // namespace ftncfm
