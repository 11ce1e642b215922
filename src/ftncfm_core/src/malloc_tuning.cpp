#include "ftncfm_core/malloc_tuning.h"

#include <malloc.h>

#include <climits>

namespace ftncfm {

bool tuneMallocForTorch() {
  // 32 MiB is glibc's largest mmap threshold on 64-bit; setting it also stops the dynamic
  // threshold adjustment.
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
  return mmap_ok && trim_ok;
}

}  // namespace ftncfm
