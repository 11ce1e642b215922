// Elite set of Stage 1: the top fraction of samples by Score_base within each task.
#pragma once

#include <cstdint>
#include <vector>

namespace ftncfm::influence {

// Positions (into scores) of the elites: per task, the round(fraction * n_task) highest scores, at
// least one per task; ties go to the lower position. Returned grouped by ascending task id, each
// group by descending score. Throws std::invalid_argument on a size mismatch, a fraction outside
// (0, 1] or a non-finite score.
std::vector<int64_t> selectElites(const std::vector<double>& scores,
                                  const std::vector<int64_t>& task_of_sample, double fraction);

}  // namespace ftncfm::influence
