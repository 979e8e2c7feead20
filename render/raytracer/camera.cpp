#include "render/raytracer/camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace lasyn {

PinholeCamera::PinholeCamera(const PinholeCameraOptions& camera, int width, int height) {
  if (width <= 0 || height <= 0) throw Error("camera: the image size must be positive");
  if (!camera.position.allFinite() || !camera.look_at.allFinite() || !camera.up.allFinite()) {
    throw Error("camera: position, look_at and up must be finite");
  }
  const Eigen::Vector3d view = camera.look_at - camera.position;
  if (view.norm() <= 1e-9) throw Error("camera: look_at coincides with the position");
  const Eigen::Vector3d forward = view.normalized();
  const Eigen::Vector3d right = forward.cross(camera.up);
  if (right.norm() <= 1e-9 * std::max(1.0, camera.up.norm())) {
    throw Error("camera: up is parallel to the view direction");
  }
  if (!(camera.vertical_fov_deg > 0.0 && camera.vertical_fov_deg < 180.0)) {
    throw Error("camera: vertical_fov_deg must be in (0, 180)");
  }
  origin_ = camera.position.cast<float>();
  forward_ = forward.cast<float>();
  right_ = right.normalized().cast<float>();
  up_ = right_.cross(forward_);
  half_height_ =
      static_cast<float>(std::tan(0.5 * camera.vertical_fov_deg * std::numbers::pi / 180.0));
  half_width_ = half_height_ * static_cast<float>(width) / static_cast<float>(height);
  inv_width_ = 1.0f / static_cast<float>(width);
  inv_height_ = 1.0f / static_cast<float>(height);
}

Eigen::Vector3f PinholeCamera::direction(float px, float py) const {
  const float sx = (2.0f * px * inv_width_ - 1.0f) * half_width_;
  const float sy = (1.0f - 2.0f * py * inv_height_) * half_height_;
  return (forward_ + sx * right_ + sy * up_).normalized();
}

}  // namespace lasyn
