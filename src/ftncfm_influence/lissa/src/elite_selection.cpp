#include "ftncfm_influence/elite_selection.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace ftncfm::influence {

std::vector<int64_t> selectElites(const std::vector<double>& scores,
                                  const std::vector<int64_t>& task_of_sample, double fraction) {
  if (scores.size() != task_of_sample.size()) {
    throw std::invalid_argument("select_elites: scores and task_of_sample differ in size");
  }
  if (!(fraction > 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument("select_elites: fraction must be in (0, 1]");
  }
  std::map<int64_t, std::vector<int64_t>> by_task;
  for (size_t i = 0; i < scores.size(); ++i) {
    if (!std::isfinite(scores[i])) {
      throw std::invalid_argument("select_elites: score at position " + std::to_string(i) +
                                  " is NaN/Inf");
    }
    by_task[task_of_sample[i]].push_back(static_cast<int64_t>(i));
  }
  std::vector<int64_t> elites;
  for (auto& [task, members] : by_task) {
    (void)task;
    std::stable_sort(members.begin(), members.end(), [&](int64_t a, int64_t b) {
      return scores[static_cast<size_t>(a)] > scores[static_cast<size_t>(b)];
    });
    const auto n = static_cast<int64_t>(members.size());
    const int64_t k = std::clamp<int64_t>(std::llround(fraction * static_cast<double>(n)), 1, n);
    elites.insert(elites.end(), members.begin(), members.begin() + k);
  }
  return elites;
}

}  // namespace ftncfm::influence
