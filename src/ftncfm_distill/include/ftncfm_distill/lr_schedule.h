// Learning-rate schedules as pure functions of the iteration, so a resumed run needs no scheduler
// state and both optimizers follow their own schedule.
#pragma once

#include <cstdint>

#include "ftncfm_distill/distill_params.h"

namespace ftncfm {
namespace distill {

// The rate for iteration (0-based) of a run capped at max_iterations, starting from base_lr.
double scheduledLr(const ScheduleParams& schedule, double base_lr, int64_t iteration,
                   int64_t max_iterations);

}  // namespace distill
}  // namespace ftncfm
