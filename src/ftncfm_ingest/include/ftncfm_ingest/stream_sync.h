// Sampling recorded streams at step times: nearest neighbour or linear interpolation, within
// a tolerance. Times are integer nanoseconds so a long grid does not drift.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "ftncfm_ingest/ingest_params.h"

namespace ftncfm::ingest {

// Index of the time in `times` (sorted ascending) closest to t, if within tolerance_ns.
std::optional<size_t> nearestIndex(const std::vector<int64_t>& times, int64_t t,
                                   int64_t tolerance_ns);

// One scalar signal (a joint position) over time.
class ScalarSeries {
 public:
  void push(int64_t t_ns, double value);
  // Orders by time (stable); needed once all pushes are done, before at().
  void finalize();
  bool empty() const { return times_.empty(); }
  int64_t firstTime() const { return times_.front(); }
  int64_t lastTime() const { return times_.back(); }
  // kNearest: the closest value within tolerance. kLinear: interpolates between the two
  // neighbours of t when one of them is within tolerance; at the ends, the nearest value.
  std::optional<double> at(int64_t t_ns, StateSync sync, int64_t tolerance_ns) const;

 private:
  std::vector<int64_t> times_;
  std::vector<double> values_;
};

}  // namespace ftncfm::ingest
