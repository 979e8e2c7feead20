#include "render/raytracer/embree_scene.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace lasyn {

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  RTCGeometry geometry = nullptr;
  float* vertex_buffer = nullptr;  // owned by Embree, 3 floats per vertex
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3i> triangles;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (geometry) rtcReleaseGeometry(geometry);
    if (device) rtcReleaseDevice(device);
  }

  void check(const char* action) const {
    const RTCError error = rtcGetDeviceError(device);
    if (error != RTC_ERROR_NONE) {
      throw Error(fmt::format("embree: {} failed (error {})", action, static_cast<int>(error)));
    }
  }

  void upload(const std::vector<Eigen::Vector3f>& new_positions) {
    positions = new_positions;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      for (int k = 0; k < 3; ++k) vertex_buffer[3 * i + k] = positions[i][k];
    }
  }
};

EmbreeScene::EmbreeScene(const std::vector<Eigen::Vector3f>& positions,
                         const std::vector<Eigen::Vector3i>& triangles, GeometryUpdate update)
    : impl_(std::make_unique<Impl>()) {
  if (positions.empty() || triangles.empty()) throw Error("embree scene: the mesh is empty");
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw Error("embree: cannot create a device");
  impl_->triangles = triangles;
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_LOW);
  impl_->geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(impl_->geometry, update == GeometryUpdate::Refit
                                                  ? RTC_BUILD_QUALITY_REFIT
                                                  : RTC_BUILD_QUALITY_LOW);
  impl_->vertex_buffer = static_cast<float*>(
      rtcSetNewGeometryBuffer(impl_->geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                              3 * sizeof(float), positions.size()));
  auto* index_buffer = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(impl_->geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), triangles.size()));
  impl_->check("allocating the mesh buffers");
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) index_buffer[3 * t + k] = static_cast<unsigned>(triangles[t][k]);
  }
  impl_->upload(positions);
  rtcCommitGeometry(impl_->geometry);
  rtcAttachGeometry(impl_->scene, impl_->geometry);
  rtcCommitScene(impl_->scene);
  impl_->check("building the BVH");
}

EmbreeScene::~EmbreeScene() = default;

const std::vector<Eigen::Vector3f>& EmbreeScene::positions() const { return impl_->positions; }

const std::vector<Eigen::Vector3i>& EmbreeScene::triangles() const { return impl_->triangles; }

void EmbreeScene::update(const std::vector<Eigen::Vector3f>& positions) {
  if (positions.size() != impl_->positions.size()) {
    throw Error(fmt::format("embree scene: {} positions for {} vertices", positions.size(),
                            impl_->positions.size()));
  }
  impl_->upload(positions);
  rtcUpdateGeometryBuffer(impl_->geometry, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(impl_->geometry);
  rtcCommitScene(impl_->scene);
  impl_->check("updating the BVH");
}

namespace {

RTCRay make_ray(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_near,
                float t_far) {
  RTCRay ray{};
  ray.org_x = origin.x();
  ray.org_y = origin.y();
  ray.org_z = origin.z();
  ray.dir_x = dir.x();
  ray.dir_y = dir.y();
  ray.dir_z = dir.z();
  ray.tnear = t_near;
  ray.tfar = t_far;
  ray.mask = 0xffffffffu;
  return ray;
}

}  // namespace

RayHit EmbreeScene::intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                              float t_near, float t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit ray_hit{};
  ray_hit.ray = make_ray(origin, dir, t_near, t_far);
  ray_hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &ray_hit);
  RayHit hit;
  if (ray_hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.triangle = static_cast<int>(ray_hit.hit.primID);
  // Moeller-Trumbore in double on the triangle alone; a hit that Embree's watertight test
  // accepted on an edge may land a rounding error outside, so the barycentrics are clamped.
  const Eigen::Vector3i& tri = impl_->triangles[hit.triangle];
  const Eigen::Vector3d p0 = impl_->positions[tri[0]].cast<double>();
  const Eigen::Vector3d e1 = impl_->positions[tri[1]].cast<double>() - p0;
  const Eigen::Vector3d e2 = impl_->positions[tri[2]].cast<double>() - p0;
  const Eigen::Vector3d d = dir.cast<double>();
  const Eigen::Vector3d to_origin = origin.cast<double>() - p0;
  const Eigen::Vector3d p = d.cross(e2);
  const Eigen::Vector3d q = to_origin.cross(e1);
  const double det = e1.dot(p);
  const Eigen::Vector3d n = e1.cross(e2);
  if (std::abs(det) > 0.0) {
    double u = to_origin.dot(p) / det;
    double v = d.dot(q) / det;
    u = std::clamp(u, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0 - u);
    hit.u = static_cast<float>(u);
    hit.v = static_cast<float>(v);
    hit.t = static_cast<float>(e2.dot(q) / det);
  } else {  // the ray grazes the triangle's plane: keep Embree's answer
    hit.u = ray_hit.hit.u;
    hit.v = ray_hit.hit.v;
    hit.t = ray_hit.ray.tfar;
  }
  const double length = n.norm();
  hit.geometric_normal =
      length > 0.0 ? Eigen::Vector3f((n / length).cast<float>()) : Eigen::Vector3f::UnitZ();
  return hit;
}

bool EmbreeScene::occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_near,
                           float t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = make_ray(origin, dir, t_near, t_far);
  rtcOccluded1(impl_->scene, &context, &ray);
  return ray.tfar < 0.0f;
}

}  // namespace lasyn
