#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "ftncfm_influence/elite_selection.h"
#include "ftncfm_influence/rank_statistics.h"

namespace fi = ftncfm::influence;

TEST(EliteSelection, TopFractionPerTaskAtLeastOne) {
  // Task 0: 20 samples, score = position; task 1: 3 samples (5 % rounds to 0, still one elite).
  std::vector<double> scores;
  std::vector<int64_t> tasks;
  for (int i = 0; i < 20; ++i) {
    scores.push_back(i);
    tasks.push_back(0);
  }
  for (double s : {-3.0, -1.0, -2.0}) {
    scores.push_back(s);
    tasks.push_back(1);
  }
  // Within each task its own scale: task 1's best is chosen although all of task 0 is higher.
  EXPECT_EQ(fi::selectElites(scores, tasks, 0.05), (std::vector<int64_t>{19, 21}));
  EXPECT_EQ(fi::selectElites(scores, tasks, 0.1), (std::vector<int64_t>{19, 18, 21}));
  EXPECT_EQ(fi::selectElites(scores, tasks, 1.0).size(), scores.size());
}

TEST(EliteSelection, TiesGoToLowerPosition) {
  EXPECT_EQ(fi::selectElites({1.0, 2.0, 2.0, 0.0}, {5, 5, 5, 5}, 0.25), (std::vector<int64_t>{1}));
}

TEST(EliteSelection, RejectsBadInput) {
  EXPECT_THROW(fi::selectElites({1.0}, {0, 1}, 0.05), std::invalid_argument);
  EXPECT_THROW(fi::selectElites({1.0}, {0}, 0.0), std::invalid_argument);
  EXPECT_THROW(fi::selectElites({std::nan("")}, {0}, 0.5), std::invalid_argument);
}

TEST(RankStatistics, KnownValues) {
  EXPECT_NEAR(fi::pearsonCorrelation({1, 2, 3}, {2, 4, 6}), 1.0, 1e-12);
  EXPECT_NEAR(fi::pearsonCorrelation({1, 2, 3}, {3, 2, 1}), -1.0, 1e-12);
  // Monotone but non-linear: Spearman 1, Pearson below 1.
  EXPECT_NEAR(fi::spearmanCorrelation({1, 2, 3, 4}, {1, 8, 27, 1000}), 1.0, 1e-12);
  EXPECT_LT(fi::pearsonCorrelation({1, 2, 3, 4}, {1, 8, 27, 1000}), 0.9);
  // Ties get average ranks: x ranks (0.5, 0.5, 2), y ranks (0, 1, 2).
  EXPECT_NEAR(fi::spearmanCorrelation({1, 1, 2}, {1, 2, 3}), 0.8660254037844386, 1e-12);
  EXPECT_NEAR(fi::cosineSimilarity({1, 0}, {0, 1}), 0.0, 1e-12);
}
