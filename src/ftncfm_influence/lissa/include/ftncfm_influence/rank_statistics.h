// Agreement measures used to validate scores: cosine, Pearson and Spearman (average ranks for
// ties).
#pragma once

#include <vector>

namespace ftncfm::influence {

double cosine_similarity(const std::vector<double>& a, const std::vector<double>& b);
double pearson_correlation(const std::vector<double>& a, const std::vector<double>& b);
double spearman_correlation(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace ftncfm::influence
