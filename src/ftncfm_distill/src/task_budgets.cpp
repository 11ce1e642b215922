#include "ftncfm_distill/task_budgets.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ftncfm {
namespace distill {

std::vector<int64_t> taskBudgets(const std::vector<int64_t>& sample_counts, double ratio) {
  if (!(ratio > 0.0 && ratio <= 1.0)) {
    throw std::invalid_argument("ratio must be in (0, 1], got " + std::to_string(ratio));
  }
  int64_t total_samples = 0;
  for (int64_t count : sample_counts) {
    if (count < 0) throw std::invalid_argument("a task's sample count is negative");
    total_samples += count;
  }
  const size_t tasks = sample_counts.size();
  std::vector<int64_t> budgets(tasks, 0);
  if (total_samples == 0) return budgets;

  const int64_t total =
      static_cast<int64_t>(std::llround(ratio * static_cast<double>(total_samples)));
  std::vector<double> remainders(tasks, 0.0);
  int64_t assigned = 0;
  for (size_t t = 0; t < tasks; ++t) {
    const double quota = ratio * static_cast<double>(sample_counts[t]);
    budgets[t] = std::min(sample_counts[t], static_cast<int64_t>(std::floor(quota)));
    remainders[t] = quota - static_cast<double>(budgets[t]);
    assigned += budgets[t];
  }
  std::vector<size_t> order(tasks);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return remainders[a] > remainders[b]; });
  for (size_t k = 0; k < tasks && assigned < total; ++k) {
    const size_t t = order[k];
    if (budgets[t] < sample_counts[t]) {
      ++budgets[t];
      ++assigned;
    }
  }
  for (size_t t = 0; t < tasks; ++t) {
    if (sample_counts[t] > 0 && budgets[t] == 0) budgets[t] = 1;
  }
  return budgets;
}

}  // namespace distill
}  // namespace ftncfm
