// PCA of the feature vectors h to 3-D for rviz (docs/rviz.md): fitted once on the real samples,
// then applied unchanged to real and synthetic samples, so the axes do not move when weights or
// the coreset change. Eigen, ROS-free.
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace ftncfm::bringup {

class EmbeddingPca {
 public:
  // Principal axes of the rows (each one h, all of one dimension), largest variance first. Each
  // axis' sign makes its largest-magnitude entry positive, so the same data always gives the
  // same picture. Coordinates are scaled so the first axis has standard deviation `scale`.
  // Throws std::invalid_argument for fewer than 2 rows or rows of different dimensions.
  static EmbeddingPca fit(const std::vector<std::vector<float>>& rows, double scale = 1.0);

  Eigen::Vector3d project(const std::vector<float>& h) const;  // throws on a wrong dimension
  int dimension() const { return static_cast<int>(mean_.size()); }
  // Variance of the data along each axis (before scaling), largest first; 0 past the rank.
  const Eigen::Vector3d& variances() const { return variances_; }

 private:
  Eigen::VectorXd mean_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> axes_;  // D x 3, scaled
  Eigen::Vector3d variances_ = Eigen::Vector3d::Zero();
};

}  // namespace ftncfm::bringup
