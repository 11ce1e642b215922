#include "ftncfm_sim/seeded_random.h"

#include <cmath>

#include "ftncfm_core/checksum.h"

namespace ftncfm {
namespace sim {

SeededRandom::SeededRandom(uint64_t seed, const std::string& label) : state_(seed) {
  // The legacy basis keeps every recorded scene layout as it was (checksum.h).
  state_ ^= fnv1a64(label, kFnv1a64LegacyBasis);
  next();
}

uint64_t SeededRandom::next() {
  uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double SeededRandom::uniform(double lo, double hi) {
  const double u = static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
  return lo + (hi - lo) * u;
}

double SeededRandom::normal() {
  constexpr double kTwoPi = 6.283185307179586;
  const double u = 1.0 - uniform(0.0, 1.0);  // (0, 1]: log(u) is finite
  return std::sqrt(-2.0 * std::log(u)) * std::cos(kTwoPi * uniform(0.0, 1.0));
}

size_t SeededRandom::index(size_t n) { return static_cast<size_t>(next() % n); }

}  // namespace sim
}  // namespace ftncfm
