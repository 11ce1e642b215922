#include "ftncfm_influence/rank_statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace ftncfm::influence {
namespace {

void checkPair(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) {
    throw std::invalid_argument("correlation: need two vectors of equal size >= 2");
  }
}

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return x[i] < x[j]; });
  std::vector<double> r(x.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double average = 0.5 * static_cast<double>(i + j);
    for (size_t k = i; k <= j; ++k) r[order[k]] = average;
    i = j + 1;
  }
  return r;
}

}  // namespace

double cosineSimilarity(const std::vector<double>& a, const std::vector<double>& b) {
  checkPair(a, b);
  double ab = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  return ab / std::sqrt(aa * bb);
}

double pearsonCorrelation(const std::vector<double>& a, const std::vector<double>& b) {
  checkPair(a, b);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  std::vector<double> ca(a.size()), cb(b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ca[i] = a[i] - ma;
    cb[i] = b[i] - mb;
  }
  return cosineSimilarity(ca, cb);
}

double spearmanCorrelation(const std::vector<double>& a, const std::vector<double>& b) {
  return pearsonCorrelation(ranks(a), ranks(b));
}

}  // namespace ftncfm::influence
