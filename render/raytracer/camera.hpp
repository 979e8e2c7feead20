#pragma once

#include <Eigen/Core>

namespace lasyn {

// A pinhole camera on an image of width x height pixels. It sits at `position` looking toward
// `look_at`; `up` fixes the roll; `vertical_fov_deg` is the full angle between the top and the
// bottom image edges. Pixel coordinates are continuous: (0, 0) is the top-left corner of the
// top-left pixel, (width, height) the bottom-right corner, so pixel (x, y) covers
// [x, x + 1) x [y, y + 1) and its centre is (x + 0.5, y + 0.5). Image right is forward x up,
// so a camera in front of the face (+z) looking at it sees the subject's left (+x) on the right.
struct PinholeCameraOptions {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), look_at = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  double vertical_fov_deg = 30.0;
};

class PinholeCamera {
 public:
  // Throws Error unless the image size is positive, the vectors finite, look_at distinct from
  // position, up not parallel to the view direction and the fov in (0, 180) degrees.
  PinholeCamera(const PinholeCameraOptions& camera, int width, int height);

  const Eigen::Vector3f& origin() const { return origin_; }
  const Eigen::Vector3f& forward() const { return forward_; }
  // The unit direction of the ray through the image point (px, py).
  Eigen::Vector3f direction(float px, float py) const;

 private:
  Eigen::Vector3f origin_, forward_, right_, up_;
  float half_width_, half_height_;  // of the image plane at distance 1
  float inv_width_, inv_height_;
};

}  // namespace lasyn
