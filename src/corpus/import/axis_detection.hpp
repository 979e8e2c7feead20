#pragma once

// Which of a capture volume's axes is up and which is forward for the subject, and the rotation
// from the file's axes to lasyn's world axes (y up, z forward, x to the subject's left, as the
// head frame at rest). The head pose fit would find the head frame in any axes; this rotation
// only makes the head's pose in the corpus BVH upright, as viewers and the head-motion model
// expect.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

struct SignedAxis {
  int axis = 1;  // 0 x, 1 y, 2 z
  int sign = 1;  // +1 or -1

  Eigen::Vector3d vector() const;
  std::string name() const;  // "y", "-z", ...
  friend bool operator==(const SignedAxis&, const SignedAxis&) = default;
};

// "x", "y", "z", "-x", "-y", "-z" (a leading "+" allowed). Throws Error naming `option`.
SignedAxis parse_signed_axis(std::string_view text, const std::string& option);

struct CaptureAxes {
  SignedAxis up, forward;
};

// The axes of a recording whose template markers (frames x 3 per marker of `present`, the
// template indices they are, no NaN) are given: each of up to 100 frames spread over the
// recording is fitted rigidly by its stable markers (forehead, nose bridge; head_fit_weights) to
// the template, and the template's up (y) and forward (z)
// directions, carried into the file by the fits and summed, name the file's axes: up the axis
// nearest to the summed up direction, forward the nearest of the other two. An axis given is
// taken as it is, and the other found among the axes perpendicular to it. Throws Error naming
// `file` when given axes are not perpendicular, or when one lies more than 60 degrees from the
// direction the markers give it (a wrong flag, not a tilted head).
CaptureAxes detect_capture_axes(const Eigen::MatrixXd& template_markers,
                                const std::vector<int>& present, std::optional<SignedAxis> up,
                                std::optional<SignedAxis> forward, const std::string& file);

// The rotation taking file coordinates to lasyn's world axes: up to y, forward to z.
Eigen::Matrix3d capture_to_world(const CaptureAxes& axes);

}  // namespace lasyn
