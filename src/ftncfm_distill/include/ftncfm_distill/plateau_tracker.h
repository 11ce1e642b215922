// The plateau stopping rule: the loss of a minmax game is noisy (fresh frequencies every
// iteration), so it compares means over windows of iterations, not single values.
#pragma once

#include <cstdint>

namespace ftncfm {
namespace distill {

class PlateauTracker {
 public:
  // window = 0 disables the rule (update() never says stop).
  PlateauTracker(int64_t window, int64_t patience, double min_improvement);

  // Adds one iteration's loss; true when `patience` whole windows in a row have not brought the
  // window mean below (1 - min_improvement) times the best window mean so far.
  bool update(double loss);

  // The whole state, for checkpoints (a resumed tracker decides exactly as the original).
  struct State {
    double best = 0.0;  // best window mean; meaningful once has_best
    bool has_best = false;
    int64_t stale_windows = 0;  // whole windows since the best
    double window_sum = 0.0;    // sum of the current, incomplete window
    int64_t window_count = 0;
  };
  const State& state() const { return state_; }
  void setState(const State& state) { state_ = state; }

 private:
  int64_t window_;
  int64_t patience_;
  double min_improvement_;
  State state_;
};

}  // namespace distill
}  // namespace ftncfm
