#pragma once

// The 3-D thin-plate (biharmonic) interpolant of values given at scattered points:
//   f(y) = sum_i w_i |y - y_i| + A y + b,
// the kernel |r| with an affine part, solved so that f(y_i) = v_i at every centre y_i and the
// weights are orthogonal to the affine functions. It reproduces affine fields exactly and is the
// smoothest interpolant in the biharmonic sense, so it needs no width to tune.
#include <Eigen/Core>

namespace lasyn {

class ThinPlateSpline {
 public:
  // `centres` 3 x n, n >= 4 points not all in one plane, finite; `values` d x n. Throws Error
  // otherwise, naming `what`.
  ThinPlateSpline(const Eigen::Matrix3Xd& centres, const Eigen::MatrixXd& values, const char* what);

  // d x m: the interpolant at `points` (3 x m).
  Eigen::MatrixXd evaluate(const Eigen::Matrix3Xd& points) const;

 private:
  Eigen::Matrix3Xd centres_;
  Eigen::MatrixXd kernel_weights_;  // d x n
  Eigen::MatrixXd affine_;          // d x 4: [A | b]
};

}  // namespace lasyn
