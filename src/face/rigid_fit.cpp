#include "face/rigid_fit.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

// Below this ratio of the second to the first singular value of the cross-covariance the points
// are collinear up to rounding (exactly collinear points give about 1e-16), and the rotation
// about their common line is arbitrary.
constexpr double kCollinear = 1e-10;

// Throws unless every weight is finite and non-negative, every weighted point finite, and at
// least three points weighted.
void check_inputs(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to,
                  const Eigen::VectorXd& weights) {
  if (from.cols() != to.cols() || weights.size() != from.cols()) {
    throw Error(fmt::format("rigid fit: {} points to map onto {} points with {} weights",
                            from.cols(), to.cols(), weights.size()));
  }
  int weighted = 0;
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]) || weights[i] < 0) {
      throw Error(fmt::format(
          "rigid fit: weight {} of point {} is not a finite non-negative number", weights[i], i));
    }
    if (weights[i] == 0) continue;
    if (!from.col(i).allFinite() || !to.col(i).allFinite()) {
      throw Error(fmt::format("rigid fit: point {} has a non-finite coordinate", i));
    }
    ++weighted;
  }
  if (weighted < 3) {
    throw Error(fmt::format(
        "rigid fit: {} weighted points, but a rotation needs at least 3 that are not collinear",
        weighted));
  }
}

// A power of two that brings the largest weighted magnitude near 1: scaling by it is exact, and
// keeps sums of squares of huge coordinates or weights from overflowing.
int scale_exponent(double largest) {
  int exponent = 0;
  std::frexp(largest, &exponent);
  return largest > 0 ? -exponent : 0;
}

double largest_weighted_coordinate(const Eigen::Matrix3Xd& points, const Eigen::VectorXd& weights) {
  double largest = 0;
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (weights[i] > 0) largest = std::max(largest, points.col(i).cwiseAbs().maxCoeff());
  }
  return largest;
}

Eigen::Vector3d weighted_centroid(const Eigen::Matrix3Xd& points, const Eigen::VectorXd& weights) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (weights[i] > 0) sum += weights[i] * points.col(i);
  }
  return sum / weights.sum();
}

// sum_i w_i (from_i - from_centroid) (to_i - to_centroid)^T
Eigen::Matrix3d cross_covariance(const Eigen::Matrix3Xd& from, const Eigen::Vector3d& from_centroid,
                                 const Eigen::Matrix3Xd& to, const Eigen::Vector3d& to_centroid,
                                 const Eigen::VectorXd& weights) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (weights[i] > 0) {
      sum += weights[i] * (from.col(i) - from_centroid) * (to.col(i) - to_centroid).transpose();
    }
  }
  return sum;
}

}  // namespace

Eigen::Isometry3d fit_rigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to,
                            const Eigen::VectorXd& weights) {
  check_inputs(from, to, weights);
  const int point_exponent = scale_exponent(std::max(largest_weighted_coordinate(from, weights),
                                                     largest_weighted_coordinate(to, weights)));
  const Eigen::Matrix3Xd a =
      from.unaryExpr([&](double v) { return std::ldexp(v, point_exponent); });
  const Eigen::Matrix3Xd b = to.unaryExpr([&](double v) { return std::ldexp(v, point_exponent); });
  const int weight_exponent = scale_exponent(weights.maxCoeff());
  const Eigen::VectorXd w =
      weights.unaryExpr([&](double v) { return std::ldexp(v, weight_exponent); });

  const Eigen::Vector3d a_centroid = weighted_centroid(a, w);
  const Eigen::Vector3d b_centroid = weighted_centroid(b, w);
  // The rotation maximizes trace(R H) for H = sum w a b^T: with H = U S V^T, R = V U^T, or, when
  // that is a reflection, V diag(1, 1, -1) U^T, giving up the least of the trace.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross_covariance(a, a_centroid, b, b_centroid, w),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d singular = svd.singularValues();
  if (!(singular[1] > kCollinear * singular[0])) {
    throw Error("rigid fit: the weighted points are collinear, so the rotation is not determined");
  }
  Eigen::Matrix3d v = svd.matrixV();
  if ((v * svd.matrixU().transpose()).determinant() < 0) v.col(2) = -v.col(2);

  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = v * svd.matrixU().transpose();
  const Eigen::Vector3d translation = b_centroid - transform.linear() * a_centroid;
  transform.translation() =
      translation.unaryExpr([&](double t) { return std::ldexp(t, -point_exponent); });
  return transform;
}

}  // namespace lasyn
