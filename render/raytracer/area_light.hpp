#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace lasyn {

// A one-sided rectangular area light of uniform emitted radiance L = color * intensity. The
// rectangle is centred on `position`, faces `look_at` (its normal n points there) and spans
// `width` along the horizontal axis s = normalize(world_up x n) (world x when n is vertical)
// and `height` along t = n x s.
//
// Sampling picks a point uniformly on the rectangle (area pdf 1 / A) and converts to solid
// angle at the shaded point x: pdf = |x - y|^2 / (A cos(theta_y)), theta_y between n and the
// direction from the light point y back to x. A point behind the light's plane sees none of it.
struct LightSample {
  Eigen::Vector3f direction;  // unit, from the shaded point to the light point
  float distance = 0.0f;
  float pdf = 0.0f;  // solid angle; 0 when the light faces away
};

struct AreaLightOptions {
  std::string name;  // for messages
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), look_at = Eigen::Vector3d::Zero();
  double width = 0, height = 0;
  Eigen::Vector3d color = Eigen::Vector3d::Ones();  // linear RGB, scaled by intensity
  double intensity = 1;
};

class AreaLight {
 public:
  // Throws Error naming the light unless its vectors are finite, position and look_at differ,
  // width and height are positive and color and intensity non-negative.
  explicit AreaLight(const AreaLightOptions& light);

  const Eigen::Vector3f& radiance() const { return radiance_; }
  const Eigen::Vector3f& normal() const { return normal_; }
  float area() const { return area_; }

  LightSample sample(const Eigen::Vector3f& from, const Eigen::Vector2f& u) const;
  // The solid-angle pdf that sample() would give for direction `dir` (unit) from `from`, 0 when
  // the ray misses the emitting side.
  float pdf(const Eigen::Vector3f& from, const Eigen::Vector3f& dir) const;
  // The distance along the ray to the emitting side of the rectangle, if it hits.
  std::optional<float> intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir) const;

 private:
  Eigen::Vector3f centre_, normal_, s_axis_, t_axis_;  // axes are unit
  float half_width_, half_height_, area_;
  Eigen::Vector3f radiance_;
};

}  // namespace lasyn
