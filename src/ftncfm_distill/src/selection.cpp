#include "ftncfm_distill/selection.h"

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "ftncfm_distill/seed_stream.h"

namespace ftncfm {
namespace distill {
namespace {

void checkBudget(size_t task, int64_t count, int64_t budget) {
  if (budget < 0 || budget > count) {
    throw std::invalid_argument("selection: task " + std::to_string(task) + " has budget " +
                                std::to_string(budget) + " for " + std::to_string(count) +
                                " samples");
  }
}

}  // namespace

std::vector<std::vector<int64_t>> selectRandom(const std::vector<int64_t>& counts,
                                               const std::vector<int64_t>& budgets, uint64_t seed) {
  if (counts.size() != budgets.size()) {
    throw std::invalid_argument("selection: " + std::to_string(counts.size()) + " tasks, " +
                                std::to_string(budgets.size()) + " budgets");
  }
  std::vector<std::vector<int64_t>> rows(counts.size());
  for (size_t t = 0; t < counts.size(); ++t) {
    checkBudget(t, counts[t], budgets[t]);
    // Partial Fisher-Yates: the first budget places of a seeded shuffle.
    std::vector<int64_t> order(static_cast<size_t>(counts[t]));
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 generator(deriveSeed(seed, SeedStream::kSelection, t));
    for (int64_t i = 0; i < budgets[t]; ++i) {
      const auto span = static_cast<uint64_t>(counts[t] - i);
      const auto j = i + static_cast<int64_t>(generator() % span);
      std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(j)]);
    }
    rows[t].assign(order.begin(), order.begin() + budgets[t]);
    std::sort(rows[t].begin(), rows[t].end());
  }
  return rows;
}

std::vector<std::vector<int64_t>> selectTopK(const std::vector<std::vector<double>>& weights,
                                             const std::vector<int64_t>& budgets) {
  if (weights.size() != budgets.size()) {
    throw std::invalid_argument("selection: " + std::to_string(weights.size()) + " tasks, " +
                                std::to_string(budgets.size()) + " budgets");
  }
  std::vector<std::vector<int64_t>> rows(weights.size());
  for (size_t t = 0; t < weights.size(); ++t) {
    const auto count = static_cast<int64_t>(weights[t].size());
    checkBudget(t, count, budgets[t]);
    std::vector<int64_t> order(static_cast<size_t>(count));
    std::iota(order.begin(), order.end(), 0);
    const auto& w = weights[t];
    std::stable_sort(order.begin(), order.end(), [&w](int64_t a, int64_t b) {
      return w[static_cast<size_t>(a)] > w[static_cast<size_t>(b)];
    });
    rows[t].assign(order.begin(), order.begin() + budgets[t]);
  }
  return rows;
}

}  // namespace distill
}  // namespace ftncfm
