#include "ftncfm_bringup/embedding_pca.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ftncfm::bringup {

EmbeddingPca EmbeddingPca::fit(const std::vector<std::vector<float>>& rows, double scale) {
  if (rows.size() < 2) {
    throw std::invalid_argument("embedding PCA: needs at least 2 feature vectors, got " +
                                std::to_string(rows.size()));
  }
  if (!(scale > 0.0)) throw std::invalid_argument("embedding PCA: scale must be > 0");
  const size_t dim = rows.front().size();
  if (dim == 0) throw std::invalid_argument("embedding PCA: empty feature vectors");
  Eigen::MatrixXd data(rows.size(), dim);
  for (size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != dim) {
      throw std::invalid_argument("embedding PCA: feature vector " + std::to_string(r) + " has " +
                                  std::to_string(rows[r].size()) + " entries, the first has " +
                                  std::to_string(dim));
    }
    for (size_t c = 0; c < dim; ++c) data(r, c) = rows[r][c];
  }
  EmbeddingPca pca;
  pca.mean_ = data.colwise().mean().transpose();
  data.rowwise() -= pca.mean_.transpose();
  const Eigen::MatrixXd covariance = data.transpose() * data / static_cast<double>(rows.size() - 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);  // ascending
  pca.axes_.setZero(dim, 3);
  const int available = static_cast<int>(std::min<size_t>(3, dim));
  for (int k = 0; k < available; ++k) {
    const int column = static_cast<int>(dim) - 1 - k;
    Eigen::VectorXd axis = solver.eigenvectors().col(column);
    Eigen::Index largest = 0;
    axis.cwiseAbs().maxCoeff(&largest);
    if (axis(largest) < 0) axis = -axis;
    pca.variances_(k) = std::max(0.0, solver.eigenvalues()(column));
    pca.axes_.col(k) = axis;
  }
  // One scale for all axes keeps the picture's proportions true.
  const double first_std = std::sqrt(pca.variances_(0));
  pca.axes_ *= first_std > 0.0 ? scale / first_std : scale;
  return pca;
}

Eigen::Vector3d EmbeddingPca::project(const std::vector<float>& h) const {
  if (static_cast<int>(h.size()) != dimension()) {
    throw std::invalid_argument("embedding PCA: feature vector of " + std::to_string(h.size()) +
                                " entries, the PCA was fitted on " +
                                std::to_string(dimension()));
  }
  Eigen::VectorXd centred(h.size());
  for (size_t c = 0; c < h.size(); ++c) centred(c) = h[c] - mean_(c);
  return axes_.transpose() * centred;
}

}  // namespace ftncfm::bringup
