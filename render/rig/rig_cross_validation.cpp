#include "render/rig/rig_cross_validation.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <vector>

#include "core/error.hpp"

namespace lasyn {

RigCrossValidation::RigCrossValidation(const BoundedLeastSquaresProblem& problem,
                                       const Eigen::MatrixXd& kernel_inverse)
    : a_(problem.a), kernel_inverse_(kernel_inverse), lo_(problem.lo), hi_(problem.hi) {
  const Eigen::Index markers = kernel_inverse.rows();
  if (kernel_inverse.cols() != markers || problem.a.rows() != 3 * markers) {
    throw Error(fmt::format("rig cross-validation: a {} x {} kernel for {} marker coordinates",
                            kernel_inverse.rows(), kernel_inverse.cols(), problem.a.rows()));
  }
  for (Eigen::Index m = 0; m < markers; ++m) {
    BoundedLeastSquaresProblem without = problem;
    without.a.middleRows(3 * m, 3).setZero();
    without_.emplace_back(std::move(without));
  }
  q_ = BoundedLeastSquares(problem).q_matrix();
  held_out_a_.resize(a_.rows(), a_.cols());
  for (int m = 0; m < markers; ++m) {
    held_out_a_.middleRows(3 * m, 3).setZero();
    for (int j = 0; j < markers; ++j)
      held_out_a_.middleRows(3 * m, 3) += kernel_inverse(m, j) * a_.middleRows(3 * j, 3);
    held_out_a_.middleRows(3 * m, 3) /= kernel_inverse(m, m);
  }
}

Eigen::Vector3d RigCrossValidation::held_out_error(const Eigen::VectorXd& field, int m) const {
  const Eigen::Map<const Eigen::Matrix3Xd> offsets(field.data(), 3, kernel_inverse_.rows());
  return offsets * kernel_inverse_.row(m).transpose() / kernel_inverse_(m, m);
}

RigCrossValidation::FreeSet RigCrossValidation::free_set(const Eigen::VectorXd& w) const {
  FreeSet set;
  // Free: strictly inside the box and off the L1 kink at 0.
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    if (lo_[k] < w[k] && w[k] < hi_[k] && w[k] != 0) set.indices.push_back(k);
  }
  const auto k = static_cast<Eigen::Index>(set.indices.size());
  set.a.resize(a_.rows(), k);
  Eigen::MatrixXd q(k, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    set.a.col(i) = a_.col(set.indices[i]);
    for (Eigen::Index j = 0; j < k; ++j) q(i, j) = q_(set.indices[i], set.indices[j]);
  }
  set.q_inverse_at = q.llt().solve(set.a.transpose());
  return set;
}

Eigen::VectorXd RigCrossValidation::weights_without(int m, const FreeSet& set,
                                                    const Eigen::VectorXd& b,
                                                    const Eigen::VectorXd& previous,
                                                    const Eigen::VectorXd& w,
                                                    const Eigen::VectorXd& residual) const {
  Eigen::VectorXd w_m = w;
  if (set.indices.empty()) return w_m;
  const auto u = set.q_inverse_at.middleCols(3 * m, 3);
  const Eigen::Matrix3d s = Eigen::Matrix3d::Identity() - set.a.middleRows(3 * m, 3) * u;
  const Eigen::VectorXd delta = -u * s.partialPivLu().solve(residual.segment<3>(3 * m));
  bool inside = true;
  for (std::size_t i = 0; i < set.indices.size(); ++i) {
    const Eigen::Index k = set.indices[i];
    w_m[k] += delta[static_cast<Eigen::Index>(i)];
    inside = inside && lo_[k] <= w_m[k] && w_m[k] <= hi_[k];
  }
  if (inside) return w_m;
  // The active set changes without m: solve the masked problem itself, from there.
  Eigen::VectorXd masked = b;
  masked.segment<3>(3 * m).setZero();
  return without_[m].solve(masked, previous, w_m.cwiseMax(lo_).cwiseMin(hi_)).x;
}

double RigCrossValidation::shape_share(const Eigen::VectorXd& b, const Eigen::VectorXd& previous,
                                       const Eigen::VectorXd& w) const {
  const FreeSet set = free_set(w);
  const Eigen::VectorXd residual = b - a_ * w;
  double aa = 0, ab = 0, bb = 0;
  for (int m = 0; m < static_cast<int>(kernel_inverse_.rows()); ++m) {
    const Eigen::VectorXd w_m = weights_without(m, set, b, previous, w, residual);
    const Eigen::Vector3d markers = held_out_error(b, m);
    const Eigen::Vector3d hybrid = markers - held_out_a_.middleRows(3 * m, 3) * w_m;
    aa += hybrid.squaredNorm(), ab += hybrid.dot(markers), bb += markers.squaredNorm();
  }
  // |c a + (1 - c) b|^2 is least at c = (b.b - a.b) / |a - b|^2.
  const double spread = aa - 2 * ab + bb;
  return spread > 0 ? std::clamp((bb - ab) / spread, 0.0, 1.0) : 1.0;
}

}  // namespace lasyn
