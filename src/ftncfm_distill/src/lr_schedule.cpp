#include "ftncfm_distill/lr_schedule.h"

#include <algorithm>
#include <cmath>

namespace ftncfm {
namespace distill {

double scheduledLr(const ScheduleParams& schedule, double base_lr, int64_t iteration,
                   int64_t max_iterations) {
  switch (schedule.kind) {
    case LrSchedule::kConstant:
      return base_lr;
    case LrSchedule::kCosine: {
      const double progress =
          max_iterations > 0
              ? std::clamp(static_cast<double>(iteration) / static_cast<double>(max_iterations),
                           0.0, 1.0)
              : 0.0;
      const double f = schedule.min_lr_fraction;
      return base_lr * (f + (1.0 - f) * 0.5 * (1.0 + std::cos(M_PI * progress)));
    }
    case LrSchedule::kStep:
      return base_lr *
             std::pow(schedule.gamma, static_cast<double>(iteration / schedule.step_size));
  }
  return base_lr;
}

}  // namespace distill
}  // namespace ftncfm
