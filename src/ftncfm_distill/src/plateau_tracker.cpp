#include "ftncfm_distill/plateau_tracker.h"

namespace ftncfm {
namespace distill {

PlateauTracker::PlateauTracker(int64_t window, int64_t patience, double min_improvement)
    : window_(window), patience_(patience), min_improvement_(min_improvement) {}

bool PlateauTracker::update(double loss) {
  if (window_ <= 0) return false;
  state_.window_sum += loss;
  if (++state_.window_count < window_) return false;
  const double mean = state_.window_sum / static_cast<double>(state_.window_count);
  state_.window_sum = 0.0;
  state_.window_count = 0;
  if (!state_.has_best || mean < state_.best * (1.0 - min_improvement_)) {
    state_.best = mean;
    state_.has_best = true;
    state_.stale_windows = 0;
    return false;
  }
  return ++state_.stale_windows >= patience_;
}

}  // namespace distill
}  // namespace ftncfm
