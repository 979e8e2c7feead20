#include "render/raytracer/microfacet.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace lasyn {

float ggx_distribution(float cos_h, float alpha) {
  if (cos_h <= 0.0f) return 0.0f;
  const float a2 = alpha * alpha;
  const float d = cos_h * cos_h * (a2 - 1.0f) + 1.0f;
  return a2 / (std::numbers::pi_v<float> * d * d);
}

float ggx_smith_g1(float cos_v, float alpha) {
  if (cos_v <= 0.0f) return 0.0f;
  const float a2 = alpha * alpha;
  return 2.0f * cos_v / (cos_v + std::sqrt(a2 + (1.0f - a2) * cos_v * cos_v));
}

Eigen::Vector3f sample_ggx_visible_normal(const Eigen::Vector3f& wo, float alpha,
                                          const Eigen::Vector2f& u) {
  // Stretch to the unit-roughness configuration, where visible normals are a projected
  // hemisphere; sample it as a disc warped toward the view, then unstretch.
  const Eigen::Vector3f v = Eigen::Vector3f(alpha * wo.x(), alpha * wo.y(), wo.z()).normalized();
  const float len2 = v.x() * v.x() + v.y() * v.y();
  const Eigen::Vector3f t1 = len2 > 0.0f ? Eigen::Vector3f(-v.y(), v.x(), 0.0f) / std::sqrt(len2)
                                         : Eigen::Vector3f(1.0f, 0.0f, 0.0f);
  const Eigen::Vector3f t2 = v.cross(t1);
  const float r = std::sqrt(u.x());
  const float phi = 2.0f * std::numbers::pi_v<float> * u.y();
  const float p1 = r * std::cos(phi);
  const float s = 0.5f * (1.0f + v.z());
  const float p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * r * std::sin(phi);
  const float p3 = std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2));
  const Eigen::Vector3f nh = p1 * t1 + p2 * t2 + p3 * v;
  return Eigen::Vector3f(alpha * nh.x(), alpha * nh.y(), std::max(1e-6f, nh.z())).normalized();
}

float schlick_fresnel(float f0, float cos_theta) {
  const float m = std::clamp(1.0f - cos_theta, 0.0f, 1.0f);
  const float m2 = m * m;
  return f0 + (1.0f - f0) * m2 * m2 * m;
}

float GgxLobe::eval_cos(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
  if (wo.z() <= 0.0f || wi.z() <= 0.0f) return 0.0f;
  const Eigen::Vector3f h = (wo + wi).normalized();
  const float d = ggx_distribution(h.z(), alpha);
  const float g = ggx_smith_g1(wo.z(), alpha) * ggx_smith_g1(wi.z(), alpha);
  return schlick_fresnel(f0, wo.dot(h)) * d * g / (4.0f * wo.z());
}

float GgxLobe::pdf(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
  if (wo.z() <= 0.0f || wi.z() <= 0.0f) return 0.0f;
  const Eigen::Vector3f h = (wo + wi).normalized();
  return ggx_smith_g1(wo.z(), alpha) * ggx_distribution(h.z(), alpha) / (4.0f * wo.z());
}

Eigen::Vector3f GgxLobe::sample(const Eigen::Vector3f& wo, const Eigen::Vector2f& u) const {
  const Eigen::Vector3f h = sample_ggx_visible_normal(wo, alpha, u);
  return 2.0f * wo.dot(h) * h - wo;
}

}  // namespace lasyn
