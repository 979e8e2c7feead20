#include "render/raytracer/area_light.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.hpp"

namespace lasyn {

AreaLight::AreaLight(const AreaLightOptions& light) {
  const std::string what = "light '" + light.name + "'";
  if (!light.position.allFinite() || !light.look_at.allFinite() || !light.color.allFinite() ||
      !std::isfinite(light.intensity) || !std::isfinite(light.width) ||
      !std::isfinite(light.height)) {
    throw Error(what + ": its values must be finite");
  }
  const Eigen::Vector3d aim = light.look_at - light.position;
  if (aim.norm() <= 1e-9) throw Error(what + ": look_at coincides with the position");
  if (light.width <= 0.0 || light.height <= 0.0) throw Error(what + ": size must be positive");
  if (light.intensity < 0.0 || (light.color.array() < 0.0).any()) {
    throw Error(what + ": color and intensity must be non-negative");
  }
  const Eigen::Vector3d n = aim.normalized();
  Eigen::Vector3d s = Eigen::Vector3d::UnitY().cross(n);
  if (s.norm() < 1e-6) s = Eigen::Vector3d::UnitX();
  s.normalize();
  centre_ = light.position.cast<float>();
  normal_ = n.cast<float>();
  s_axis_ = s.cast<float>();
  t_axis_ = n.cross(s).normalized().cast<float>();
  half_width_ = static_cast<float>(0.5 * light.width);
  half_height_ = static_cast<float>(0.5 * light.height);
  area_ = static_cast<float>(light.width * light.height);
  radiance_ = (light.color * light.intensity).cast<float>();
}

LightSample AreaLight::sample(const Eigen::Vector3f& from, const Eigen::Vector2f& u) const {
  const Eigen::Vector3f point = centre_ + (2.0f * u.x() - 1.0f) * half_width_ * s_axis_ +
                                (2.0f * u.y() - 1.0f) * half_height_ * t_axis_;
  const Eigen::Vector3f offset = point - from;
  LightSample result;
  result.distance = offset.norm();
  if (!(result.distance > 0.0f)) return result;
  result.direction = offset / result.distance;
  const float cos_light = -normal_.dot(result.direction);
  if (cos_light > 0.0f) result.pdf = result.distance * result.distance / (area_ * cos_light);
  return result;
}

std::optional<float> AreaLight::intersect(const Eigen::Vector3f& origin,
                                          const Eigen::Vector3f& dir) const {
  const float cos_light = -normal_.dot(dir);
  if (cos_light <= 0.0f) return std::nullopt;
  const float distance = normal_.dot(origin - centre_) / cos_light;
  if (!(distance > 0.0f)) return std::nullopt;
  const Eigen::Vector3f local = origin + distance * dir - centre_;
  if (std::abs(local.dot(s_axis_)) > half_width_ || std::abs(local.dot(t_axis_)) > half_height_) {
    return std::nullopt;
  }
  return distance;
}

float AreaLight::pdf(const Eigen::Vector3f& from, const Eigen::Vector3f& dir) const {
  const std::optional<float> distance = intersect(from, dir);
  if (!distance) return 0.0f;
  return *distance * *distance / (area_ * -normal_.dot(dir));
}

}  // namespace lasyn
