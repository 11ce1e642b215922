#include "ftncfm_ingest/stream_sync.h"

#include <algorithm>
#include <numeric>

namespace ftncfm::ingest {

std::optional<size_t> nearestIndex(const std::vector<int64_t>& times, int64_t t,
                                   int64_t tolerance_ns) {
  if (times.empty()) return std::nullopt;
  const auto after = std::lower_bound(times.begin(), times.end(), t);
  size_t best = static_cast<size_t>(after - times.begin());
  if (best == times.size() || (best > 0 && t - times[best - 1] <= times[best] - t)) --best;
  if (std::llabs(times[best] - t) > tolerance_ns) return std::nullopt;
  return best;
}

void ScalarSeries::push(int64_t t_ns, double value) {
  times_.push_back(t_ns);
  values_.push_back(value);
}

void ScalarSeries::finalize() {
  if (std::is_sorted(times_.begin(), times_.end())) return;
  std::vector<size_t> order(times_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return times_[a] < times_[b]; });
  std::vector<int64_t> times;
  std::vector<double> values;
  for (size_t i : order) {
    times.push_back(times_[i]);
    values.push_back(values_[i]);
  }
  times_.swap(times);
  values_.swap(values);
}

std::optional<double> ScalarSeries::at(int64_t t_ns, StateSync sync, int64_t tolerance_ns) const {
  if (sync == StateSync::kLinear) {
    const auto after = std::lower_bound(times_.begin(), times_.end(), t_ns);
    if (after != times_.end() && after != times_.begin() && *after != t_ns) {
      const size_t b = static_cast<size_t>(after - times_.begin());
      const size_t a = b - 1;
      if (t_ns - times_[a] <= tolerance_ns || times_[b] - t_ns <= tolerance_ns) {
        const double w =
            static_cast<double>(t_ns - times_[a]) / static_cast<double>(times_[b] - times_[a]);
        return values_[a] + w * (values_[b] - values_[a]);
      }
      return std::nullopt;
    }
  }
  const auto i = nearestIndex(times_, t_ns, tolerance_ns);
  if (!i) return std::nullopt;
  return values_[*i];
}

}  // namespace ftncfm::ingest
