// The machine's 1-minute load average, which every benchmark records beside its timings: on a
// shared machine a figure means little without it.
#pragma once

#include <cstdlib>

namespace ftncfm {

// -1 when the system does not tell.
inline double loadAverage1Min() {
  double load[1] = {-1.0};
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

}  // namespace ftncfm
