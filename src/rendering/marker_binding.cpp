#include "rendering/marker_binding.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "face/marker_set.hpp"

namespace lasyn {
namespace {

// The Gaussian's standard deviation, cm: about half the spacing of neighbouring markers.
constexpr double kNeighbourRadius = 1.0;

std::vector<int> template_markers(const MarkerLayout& layout) {
  std::vector<int> found(kMarkerCount, -1);
  for (int i = 0; i < layout.size(); ++i) {
    if (const auto t = marker_index(layout.names[static_cast<std::size_t>(i)])) found[*t] = i;
  }
  return found;
}

// The points of the template markers the actor has, in the template's order: from the actor's
// columns (`actor_side`) or from `points` in the template's own order.
Eigen::Matrix3Xd present(const std::vector<int>& template_of, const Eigen::Matrix3Xd& points,
                         bool actor_side) {
  Eigen::Matrix3Xd out(3, kMarkerCount);
  Eigen::Index n = 0;
  for (int t = 0; t < kMarkerCount; ++t) {
    if (template_of[t] >= 0) out.col(n++) = points.col(actor_side ? template_of[t] : t);
  }
  return out.leftCols(n);
}

Retargeting retarget_present(const std::vector<int>& template_of,
                             const Eigen::Matrix3Xd& actor_neutral,
                             const Eigen::Matrix3Xd& avatar_layout) {
  const Eigen::Matrix3Xd from = present(template_of, actor_neutral, true);
  if (from.cols() < 4) {
    throw Error(
        fmt::format("the motion has {} of the template's {} markers; binding it to the "
                    "avatar needs at least 4",
                    from.cols(), kMarkerCount));
  }
  return Retargeting(from, present(template_of, avatar_layout, false));
}

// Weights of the bound markers for a template marker the motion lacks at `place`: Gaussian in
// the distance, relative to the nearest (so that none underflows), summing to 1. A missing marker
// thus moves as the bound markers within a centimetre or two of it do, and the jaw's large
// motion does not reach a missing brow marker.
Eigen::VectorXd neighbour_weights(const Eigen::Matrix3Xd& bound, const Eigen::Vector3d& place) {
  const Eigen::VectorXd d2 = (bound.colwise() - place).colwise().squaredNorm().transpose();
  const Eigen::VectorXd w =
      (-(d2.array() - d2.minCoeff()) / (2 * kNeighbourRadius * kNeighbourRadius)).exp();
  return w / w.sum();
}

}  // namespace

MarkerBinding::MarkerBinding(const MarkerLayout& layout, const Eigen::Matrix3Xd& actor_neutral,
                             const Eigen::Matrix3Xd& avatar_layout)
    : template_of_(template_markers(layout)),
      retargeting_(retarget_present(template_of_, actor_neutral, avatar_layout)),
      bound_(retargeting_.warp(actor_neutral)),
      fill_(Eigen::MatrixXd::Zero(layout.size(), kMarkerCount)) {
  // Exact, so that a template marker's offset is the retargeting's to the last bit.
  for (int t = 0; t < kMarkerCount; ++t) {
    if (template_of_[t] >= 0)
      bound_.col(template_of_[t]) = avatar_layout.col(t);
    else
      fill_.col(t) = neighbour_weights(bound_, avatar_layout.col(t));
  }
}

Eigen::Matrix3Xd MarkerBinding::offsets(const Eigen::Matrix3Xd& actor_markers) const {
  if (actor_markers.cols() != bound_.cols() || !actor_markers.allFinite()) {
    throw Error(fmt::format("marker binding: expected 3 x {} finite marker positions, got 3 x {}",
                            bound_.cols(), actor_markers.cols()));
  }
  const Eigen::Matrix3Xd moved = retargeting_.warp(actor_markers) - bound_;
  Eigen::Matrix3Xd out = moved * fill_;
  for (int t = 0; t < kMarkerCount; ++t) {
    if (template_of_[t] >= 0) out.col(t) = moved.col(template_of_[t]);
  }
  return out;
}

}  // namespace lasyn
