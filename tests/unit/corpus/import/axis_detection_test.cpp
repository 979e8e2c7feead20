#include "corpus/import/axis_detection.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numeric>
#include <vector>

#include "face/marker_set.hpp"
#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;

// The neutral template seen in a capture volume whose axes are `to_file` (lasyn world -> file),
// nodding a little from frame to frame.
Eigen::MatrixXd template_in(const Eigen::Matrix3d& to_file) {
  const Eigen::VectorXd neutral = neutral_template();
  Eigen::MatrixXd frames(20, 3 * kMarkerCount);
  for (int f = 0; f < 20; ++f) {
    const Eigen::Matrix3d nod =
        Eigen::AngleAxisd(0.2 * std::sin(f), Eigen::Vector3d::UnitX()).toRotationMatrix();
    for (int m = 0; m < kMarkerCount; ++m) {
      frames.block<1, 3>(f, 3 * m) =
          (to_file * nod * neutral.segment<3>(3 * m) + Eigen::Vector3d(50, 20, 140)).transpose();
    }
  }
  return frames;
}

const std::vector<int> kAll = [] {
  std::vector<int> all(kMarkerCount);
  std::iota(all.begin(), all.end(), 0);
  return all;
}();

TEST(AxisDetection, FindsZUpAndYUp) {
  // z up, -y forward (a Vicon volume with the subject facing -y).
  Eigen::Matrix3d z_up;
  z_up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const CaptureAxes a = detect_capture_axes(template_in(z_up), kAll, {}, {}, "take.c3d");
  EXPECT_EQ(a.up.name(), "z");
  EXPECT_EQ(a.forward.name(), "-y");
  EXPECT_TRUE((capture_to_world(a) * z_up).isIdentity(1e-12));

  const CaptureAxes b =
      detect_capture_axes(template_in(Eigen::Matrix3d::Identity()), kAll, {}, {}, "t");
  EXPECT_EQ(b.up.name(), "y");
  EXPECT_EQ(b.forward.name(), "z");
  // Forward given, up still found.
  const CaptureAxes c = detect_capture_axes(template_in(z_up), kAll, {}, SignedAxis{1, -1}, "t");
  EXPECT_EQ(c.up.name(), "z");
}

TEST(AxisDetection, GivenAxesMustBePerpendicularAndAgreeWithTheMarkers) {
  EXPECT_EQ(error_of([] {
              detect_capture_axes({}, kAll, SignedAxis{2, 1}, SignedAxis{2, -1}, "take.c3d");
            }),
            "take.c3d: --up z and --forward -z are not perpendicular");
  // A y-up recording read as z-up.
  const Eigen::MatrixXd y_up = template_in(Eigen::Matrix3d::Identity());
  EXPECT_EQ(error_of([&] {
              detect_capture_axes(y_up, kAll, SignedAxis{2, 1}, {}, "take.c3d");
            }),
            "take.c3d: --up z disagrees with the stable markers, which point along y");
  EXPECT_EQ(error_of([&] {
              detect_capture_axes(y_up, kAll, SignedAxis{1, 1}, SignedAxis{2, -1}, "t.c3d");
            }),
            "t.c3d: --forward -z disagrees with the stable markers, which point along z");
  EXPECT_EQ(detect_capture_axes(y_up, kAll, SignedAxis{1, 1}, SignedAxis{2, 1}, "t").forward.name(),
            "z");
  EXPECT_EQ(error_of([] { parse_signed_axis("w", "--up"); }),
            "--up: \"w\" is not an axis (x, y, z, -x, -y or -z)");
}

}  // namespace
}  // namespace lasyn
