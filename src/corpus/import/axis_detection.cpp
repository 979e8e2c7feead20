#include "corpus/import/axis_detection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "face/marker_set.hpp"
#include "face/rigid_fit.hpp"

namespace lasyn {
namespace {

constexpr Eigen::Index kFramesToFit = 100;

// The signed axis nearest to `direction`, among the axes other than `excluded` (-1: none).
SignedAxis nearest_axis(const Eigen::Vector3d& direction, int excluded) {
  SignedAxis best;
  double largest = -1;
  for (int a = 0; a < 3; ++a) {
    if (a == excluded || std::abs(direction[a]) <= largest) continue;
    largest = std::abs(direction[a]);
    best = {a, direction[a] < 0 ? -1 : 1};
  }
  return best;
}

// The template's up and forward directions as the file sees them, summed over frames.
std::pair<Eigen::Vector3d, Eigen::Vector3d> summed_head_directions(
    const Eigen::MatrixXd& markers, const std::vector<int>& present) {
  const Eigen::Matrix3Xd from = template_positions(present);
  const Eigen::VectorXd weights = head_fit_weights(present);
  const Eigen::Index step = std::max<Eigen::Index>(1, markers.rows() / kFramesToFit);
  Eigen::Vector3d up = Eigen::Vector3d::Zero(), forward = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < markers.rows(); f += step) {
    const Eigen::VectorXd row = markers.row(f).transpose();
    const Eigen::Map<const Eigen::Matrix3Xd> to(row.data(), 3, from.cols());
    const Eigen::Matrix3d rotation = fit_rigid(from, to, weights).linear();
    up += rotation.col(1);
    forward += rotation.col(2);
  }
  return {up, forward};
}

// A given axis more than 60 degrees from where the stable markers put the head's is a mistake
// (a y-up file read with --up z), not a tilted head.
void check_given(const char* option, const std::optional<SignedAxis>& given,
                 const Eigen::Vector3d& found, const std::string& file) {
  if (!given || found.isZero() || given->vector().dot(found.normalized()) >= 0.5) return;
  throw Error(file, fmt::format("{} {} disagrees with the stable markers, which point along {}",
                                option, given->name(), nearest_axis(found, -1).name()));
}

}  // namespace

Eigen::Vector3d SignedAxis::vector() const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  v[axis] = sign;
  return v;
}

std::string SignedAxis::name() const {
  return std::string(sign < 0 ? "-" : "") + static_cast<char>('x' + axis);
}

SignedAxis parse_signed_axis(std::string_view text, const std::string& option) {
  const std::string_view given = text;
  int sign = 1;
  if (!text.empty() && (text[0] == '-' || text[0] == '+')) {
    sign = text[0] == '-' ? -1 : 1;
    text.remove_prefix(1);
  }
  if (text.size() != 1 || text[0] < 'x' || text[0] > 'z')
    throw Error(option, fmt::format("\"{}\" is not an axis (x, y, z, -x, -y or -z)", given));
  return {text[0] - 'x', sign};
}

CaptureAxes detect_capture_axes(const Eigen::MatrixXd& template_markers,
                                const std::vector<int>& present, std::optional<SignedAxis> up,
                                std::optional<SignedAxis> forward, const std::string& file) {
  if (up && forward && up->axis == forward->axis) {
    throw Error(file, fmt::format("--up {} and --forward {} are not perpendicular", up->name(),
                                  forward->name()));
  }
  const auto [up_sum, forward_sum] = summed_head_directions(template_markers, present);
  check_given("--up", up, up_sum, file);
  check_given("--forward", forward, forward_sum, file);
  if (up && forward) return {*up, *forward};
  if (forward) return {nearest_axis(up_sum, forward->axis), *forward};
  const SignedAxis found_up = up ? *up : nearest_axis(up_sum, -1);
  return {found_up, nearest_axis(forward_sum, found_up.axis)};
}

Eigen::Matrix3d capture_to_world(const CaptureAxes& axes) {
  const Eigen::Vector3d up = axes.up.vector(), forward = axes.forward.vector();
  Eigen::Matrix3d rotation;
  rotation.row(0) = up.cross(forward).transpose();  // the subject's left, as x = y cross z
  rotation.row(1) = up.transpose();
  rotation.row(2) = forward.transpose();
  return rotation;
}

}  // namespace lasyn
