// The held-out validation split: whole episodes, a fraction of each task's episodes
// (docs/algorithm.md, Data).
#pragma once

#include <cstdint>

#include "ftncfm_core/dataset.h"

namespace ftncfm::ingest {

// Fills dataset.train_indices / validation_indices. Per task with n episodes, round(fraction n)
// episodes go to validation, at least 1 when fraction > 0 and n >= 2, never all of them. The
// choice depends only on (seed, task, bag, episode), not on bag order or on other tasks.
void splitValidationEpisodes(Dataset& dataset, double fraction, uint64_t seed);

}  // namespace ftncfm::ingest
