#include "ftncfm_sim/seeded_random.h"

#include <cmath>

namespace ftncfm {
namespace sim {

SeededRandom::SeededRandom(uint64_t seed, const std::string& label) : state_(seed) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : label) {
    h ^= c;
    h *= 1099511628211ull;
  }
  state_ ^= h;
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
