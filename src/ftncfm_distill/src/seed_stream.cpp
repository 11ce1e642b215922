#include "ftncfm_distill/seed_stream.h"

namespace ftncfm {
namespace distill {
namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

uint64_t deriveSeed(uint64_t seed, SeedStream stream, uint64_t index) {
  uint64_t x = splitmix64(seed);
  x = splitmix64(x ^ static_cast<uint64_t>(stream));
  x = splitmix64(x ^ index);
  // Torch's CPU generator (mt19937) takes the seed as given; keep it below 2^63 so the Python
  // reference can pass it to torch.Generator.manual_seed unchanged.
  return x >> 1;
}

}  // namespace distill
}  // namespace ftncfm
