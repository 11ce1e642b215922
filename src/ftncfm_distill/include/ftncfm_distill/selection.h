// The real-sample baselines of stage 3 (issue 12): a seeded random subset and the influence top-k
// subset, both per task with the budgets of taskBudgets. Torch-free.
#pragma once

#include <cstdint>
#include <vector>

namespace ftncfm {
namespace distill {

// Per task t, budgets[t] distinct rows of 0..counts[t]-1 drawn uniformly without replacement by a
// generator seeded with deriveSeed(seed, kSelection, t); each task's rows sorted ascending.
// Throws std::invalid_argument when a budget is negative or exceeds its count, or the sizes differ.
std::vector<std::vector<int64_t>> selectRandom(const std::vector<int64_t>& counts,
                                               const std::vector<int64_t>& budgets, uint64_t seed);

// Per task t, the budgets[t] rows with the highest weights[t] (Score_base), ties to the lower row;
// each task's rows in descending order of weight. Same errors as selectRandom.
std::vector<std::vector<int64_t>> selectTopK(const std::vector<std::vector<double>>& weights,
                                             const std::vector<int64_t>& budgets);

}  // namespace distill
}  // namespace ftncfm
