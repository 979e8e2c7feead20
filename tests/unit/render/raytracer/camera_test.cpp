#include "render/raytracer/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace lasyn {
namespace {

double angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.cast<double>().normalized().dot(b.cast<double>().normalized()),
                              -1.0, 1.0)) *
         180.0 / std::numbers::pi;
}

// The default scene's camera: (0, -3, 78) looking at (0, -6, 0), 30 degrees.
PinholeCameraOptions default_camera() {
  return {{0.0, -3.0, 78.0}, {0.0, -6.0, 0.0}, {0.0, 1.0, 0.0}, 30.0};
}

TEST(PinholeCamera, CentreRayGoesThroughLookAt) {
  const PinholeCameraOptions c = default_camera();
  const PinholeCamera camera(c, 64, 48);
  const Eigen::Vector3f dir = camera.direction(32.0f, 24.0f);
  const Eigen::Vector3f to_target = (c.look_at - c.position).cast<float>().normalized();
  EXPECT_LT(angle_deg(dir, to_target), 1e-3);
  EXPECT_NEAR(dir.norm(), 1.0f, 1e-6f);
}

TEST(PinholeCamera, EdgesSpanTheFieldOfView) {
  PinholeCameraOptions c = default_camera();
  c.vertical_fov_deg = 40.0;
  const PinholeCamera camera(c, 80, 40);  // aspect 2
  const Eigen::Vector3f top = camera.direction(40.0f, 0.0f);
  const Eigen::Vector3f bottom = camera.direction(40.0f, 40.0f);
  EXPECT_NEAR(angle_deg(top, bottom), 40.0, 1e-3);
  EXPECT_NEAR(angle_deg(top, camera.forward()), 20.0, 1e-3);
  // Horizontal half-angle: atan(aspect * tan(20 deg)).
  const double expected =
      std::atan(2.0 * std::tan(20.0 * std::numbers::pi / 180.0)) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(angle_deg(camera.direction(0.0f, 20.0f), camera.forward()), expected, 1e-3);
}

TEST(PinholeCamera, ImageRightIsTheSubjectsLeftAndTopIsUp) {
  PinholeCameraOptions c = default_camera();
  c.position = {0.0, 0.0, 100.0};
  c.look_at = {0.0, 0.0, 0.0};
  const PinholeCamera camera(c, 64, 64);
  EXPECT_GT(camera.direction(64.0f, 32.0f).x(), 0.1f);
  EXPECT_GT(camera.direction(32.0f, 0.0f).y(), 0.1f);
}

TEST(PinholeCamera, RejectsDegenerateSetups) {
  PinholeCameraOptions c = default_camera();
  EXPECT_THROW(PinholeCamera(c, 0, 10), Error);
  c.look_at = c.position;
  EXPECT_THROW(PinholeCamera(c, 10, 10), Error);
  c = default_camera();
  c.up = Eigen::Vector3d(0.0, -3.0, -78.0);  // parallel to the view direction
  EXPECT_THROW(PinholeCamera(c, 10, 10), Error);
  c = default_camera();
  c.vertical_fov_deg = 180.0;
  EXPECT_THROW(PinholeCamera(c, 10, 10), Error);
  c.vertical_fov_deg = std::nan("");
  EXPECT_THROW(PinholeCamera(c, 10, 10), Error);
}

}  // namespace
}  // namespace lasyn
