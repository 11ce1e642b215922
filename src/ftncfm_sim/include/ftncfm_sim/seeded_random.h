// A small, fully specified random generator (splitmix64): the same seed gives the same scenes and
// actions on every platform and library version (std:: distributions are implementation-defined).
#pragma once

#include <cstdint>
#include <string>

namespace ftncfm {
namespace sim {

class SeededRandom {
 public:
  explicit SeededRandom(uint64_t seed) : state_(seed) {}
  // Seed mixed with a label, so different uses of one seed draw independent streams.
  SeededRandom(uint64_t seed, const std::string& label);
  uint64_t next();
  double uniform(double lo, double hi);  // [lo, hi)
  double normal();                       // standard normal (Box-Muller)
  size_t index(size_t n);                // [0, n)
  bool coin() { return (next() >> 63) != 0; }

 private:
  uint64_t state_;
};

}  // namespace sim
}  // namespace ftncfm
