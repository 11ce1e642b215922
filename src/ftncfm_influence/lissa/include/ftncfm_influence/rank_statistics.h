// Agreement measures used to validate scores: cosine, Pearson and Spearman (average ranks for
// ties).
#pragma once

#include <vector>

namespace ftncfm::influence {

double cosineSimilarity(const std::vector<double>& a, const std::vector<double>& b);
double pearsonCorrelation(const std::vector<double>& a, const std::vector<double>& b);
double spearmanCorrelation(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace ftncfm::influence
