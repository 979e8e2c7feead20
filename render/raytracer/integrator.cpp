#include "render/raytracer/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/raytracer/local_frame.hpp"
#include "render/raytracer/materials.hpp"

namespace lasyn {
namespace {

constexpr int kSpecularDimension = 1;
constexpr int kLobeDimension = 2;
constexpr int kAmbientDimension = 3;
constexpr int kFirstLightDimension = 4;

float power_heuristic(float pdf, float other_pdf) {
  const float a = pdf * pdf;
  return a / (a + other_pdf * other_pdf);
}

// The shading point of a hit: where secondary rays start and how the surface is oriented.
struct SurfacePoint {
  Eigen::Vector3f position, ray_origin, geometric_normal, shading_normal, albedo;
  Material material;
  std::int8_t region;
};

SurfacePoint surface_point(const ShadingScene& scene, const Eigen::Vector3f& origin,
                           const Eigen::Vector3f& dir, const RayHit& hit) {
  const Eigen::Vector3i& tri = scene.geometry.triangles()[hit.triangle];
  const float w0 = 1.0f - hit.u - hit.v;
  SurfacePoint point;
  point.position = origin + hit.t * dir;
  point.geometric_normal = hit.geometric_normal.dot(dir) > 0.0f
                               ? Eigen::Vector3f(-hit.geometric_normal)
                               : hit.geometric_normal;
  const auto& normals = scene.surface.normals;
  Eigen::Vector3f shading =
      w0 * normals[tri[0]] + hit.u * normals[tri[1]] + hit.v * normals[tri[2]];
  if (shading.dot(point.geometric_normal) < 0.0f) shading = -shading;  // seen from inside
  const float length = shading.norm();
  // Interpolated normals can face away from the viewer at silhouettes; shading would be black.
  point.shading_normal = length > 0.0f && shading.dot(dir) < 0.0f
                             ? Eigen::Vector3f(shading / length)
                             : point.geometric_normal;
  const auto& albedo = scene.surface.albedo;
  point.albedo = w0 * albedo[tri[0]] + hit.u * albedo[tri[1]] + hit.v * albedo[tri[2]];
  point.material = scene.surface.materials[hit.triangle];
  const int nearest = w0 >= hit.u && w0 >= hit.v ? 0 : (hit.u >= hit.v ? 1 : 2);
  point.region = scene.surface.regions[tri[nearest]];
  // Far enough off the surface to clear float rounding at the point's magnitude.
  const float offset = 2e-4f * (1.0f + point.position.cwiseAbs().maxCoeff());
  point.ray_origin = point.position + offset * point.geometric_normal;
  return point;
}

Eigen::Vector3f light_sampling(const ShadingScene& scene, const SurfacePoint& point,
                               const Bsdf& bsdf, const PixelSampler& sampler, int sample,
                               RayCounts& counts) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  const auto& lights = scene.lights;
  for (std::size_t k = 0; k < lights.size(); ++k) {
    const LightSample ls =
        lights[k].sample(point.position, sampler.get_2d(sample, kFirstLightDimension + k));
    if (!(ls.pdf > 0.0f) || point.geometric_normal.dot(ls.direction) <= 0.0f) continue;
    const Eigen::Vector3f diffuse = bsdf.eval_diffuse(ls.direction);
    float specular = 0.0f;
    if (bsdf.has_specular()) {
      specular = bsdf.eval_specular(ls.direction) *
                 power_heuristic(ls.pdf, bsdf.specular_pdf(ls.direction));
    }
    const Eigen::Vector3f reflectance = diffuse.array() + specular;
    if (reflectance.maxCoeff() <= 0.0f) continue;
    ++counts.shadow;
    if (scene.geometry.occluded(point.ray_origin, ls.direction, 0.0f, ls.distance * 0.999f)) {
      continue;
    }
    sum += (lights[k].radiance().array() * reflectance.array()).matrix() / ls.pdf;
  }
  return sum;
}

Eigen::Vector3f specular_sampling(const ShadingScene& scene, const SurfacePoint& point,
                                  const Bsdf& bsdf, const PixelSampler& sampler, int sample,
                                  RayCounts& counts) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  if (!bsdf.has_specular()) return sum;
  const Eigen::Vector3f wi = bsdf.sample_specular(sampler.get_2d(sample, kSpecularDimension),
                                                  sampler.get_2d(sample, kLobeDimension).x());
  if (point.geometric_normal.dot(wi) <= 0.0f) return sum;
  const float value = bsdf.eval_specular(wi);
  const float pdf = bsdf.specular_pdf(wi);
  if (!(value > 0.0f && pdf > 0.0f)) return sum;
  // Each light is its own integral, so the direction counts for every light it meets.
  for (const AreaLight& light : scene.lights) {
    const std::optional<float> distance = light.intersect(point.position, wi);
    if (!distance) continue;
    ++counts.specular;
    if (scene.geometry.occluded(point.ray_origin, wi, 0.0f, *distance * 0.999f)) continue;
    const float light_pdf = light.pdf(point.position, wi);
    sum += light.radiance() * (value * power_heuristic(pdf, light_pdf) / pdf);
  }
  return sum;
}

Eigen::Vector3f ambient(const ShadingScene& scene, const SurfacePoint& point, const Bsdf& bsdf,
                        const PixelSampler& sampler, int sample, RayCounts& counts) {
  if (scene.environment.maxCoeff() <= 0.0f) return Eigen::Vector3f::Zero();
  const LocalFrame frame(point.shading_normal);
  const Eigen::Vector3f wi =
      frame.to_world(sample_cosine_hemisphere(sampler.get_2d(sample, kAmbientDimension)));
  // Below the true surface the sky is hidden by the surface itself.
  if (point.geometric_normal.dot(wi) <= 0.0f) return Eigen::Vector3f::Zero();
  ++counts.ambient;
  if (scene.geometry.occluded(point.ray_origin, wi, 0.0f, kAmbientDistance)) {
    return Eigen::Vector3f::Zero();
  }
  return (scene.environment.array() * bsdf.ambient_reflectance().array()).matrix();
}

}  // namespace

CameraSample trace_camera_ray(const ShadingScene& scene, const Eigen::Vector3f& origin,
                              const Eigen::Vector3f& dir, const PixelSampler& sampler, int sample,
                              RayCounts& counts) {
  CameraSample result;
  ++counts.primary;
  const RayHit hit =
      scene.geometry.intersect(origin, dir, 0.0f, std::numeric_limits<float>::infinity());
  if (!hit.hit()) {
    result.radiance = scene.background;
    return result;
  }
  const SurfacePoint point = surface_point(scene, origin, dir, hit);
  const Bsdf bsdf(point.material, point.albedo, point.shading_normal, -dir);
  result.radiance = light_sampling(scene, point, bsdf, sampler, sample, counts) +
                    specular_sampling(scene, point, bsdf, sampler, sample, counts) +
                    ambient(scene, point, bsdf, sampler, sample, counts);
  result.hit = true;
  result.distance = hit.t;
  result.albedo = point.albedo;
  result.normal = point.shading_normal;
  result.region = point.region;
  return result;
}

}  // namespace lasyn
