// Per-task synthetic budgets from the data ratio (docs/algorithm.md, Data: "split across tasks in
// proportion to their sample counts, at least one per task").
#pragma once

#include <cstdint>
#include <vector>

namespace ftncfm {
namespace distill {

// Budgets b_t for tasks with sample_counts[t] real samples at ratio eta in (0, 1]: the total
// round(eta * N) is split by the largest-remainder method over the quotas eta * n_t (ties go to
// the lower task index), then every task with samples that got 0 is raised to 1 (so the sum
// exceeds round(eta * N) by at most the number of such tasks). A task with no samples gets 0.
// No budget exceeds its task's count. Throws std::invalid_argument on eta outside (0, 1] or a
// negative count.
std::vector<int64_t> taskBudgets(const std::vector<int64_t>& sample_counts, double ratio);

}  // namespace distill
}  // namespace ftncfm
