#pragma once

// Embree's own ray queries on a mesh, with nothing of the renderer around them: the reference
// the render benchmark measures the renderer's ray casting against. The scene is built as
// EmbreeScene builds the renderer's (robust, dynamic, low build quality), so the BVH is the
// same; queries run on the thread pool in blocks of 1024 rays.
#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/parallel.hpp"

namespace lasyn {

class RawEmbreeRays {
 public:
  RawEmbreeRays(const std::vector<Eigen::Vector3f>& positions,
                const std::vector<Eigen::Vector3i>& triangles)
      : device_(rtcNewDevice(nullptr)), scene_(rtcNewScene(device_)) {
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_LOW);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), positions.size()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), triangles.size()));
    for (std::size_t v = 0; v < positions.size(); ++v)
      for (int k = 0; k < 3; ++k) vertices[3 * v + k] = positions[v][k];
    for (std::size_t t = 0; t < triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) indices[3 * t + k] = static_cast<unsigned>(triangles[t][k]);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("embree failed");
  }
  ~RawEmbreeRays() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  RawEmbreeRays(const RawEmbreeRays&) = delete;
  RawEmbreeRays& operator=(const RawEmbreeRays&) = delete;

  // How many of the rays hit: nearest-hit queries, or occlusion queries up to
  // `occlusion_length` (as shadow and ambient rays are cast) when it is given.
  std::uint64_t cast(const std::vector<Eigen::Vector3f>& origins,
                     const std::vector<Eigen::Vector3f>& directions,
                     std::optional<float> occlusion_length = std::nullopt) const {
    constexpr std::size_t kBlock = 1024;
    std::vector<std::uint64_t> hits((origins.size() + kBlock - 1) / kBlock, 0);
    parallel_for(hits.size(), [&](std::size_t b) {
      for (std::size_t i = b * kBlock; i < std::min(origins.size(), (b + 1) * kBlock); ++i)
        hits[b] += occlusion_length ? occluded(origins[i], directions[i], *occlusion_length)
                                    : intersects(origins[i], directions[i]);
    });
    std::uint64_t total = 0;
    for (std::uint64_t h : hits) total += h;
    return total;
  }

 private:
  static RTCRay ray(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_far) {
    RTCRay r{};
    r.org_x = origin.x(), r.org_y = origin.y(), r.org_z = origin.z();
    r.dir_x = dir.x(), r.dir_y = dir.y(), r.dir_z = dir.z();
    r.tnear = 0.0f;
    r.tfar = t_far;
    r.mask = 0xffffffffu;
    return r;
  }
  bool intersects(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit hit{};
    hit.ray = ray(origin, dir, std::numeric_limits<float>::infinity());
    hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &hit);
    return hit.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }
  bool occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float length) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r = ray(origin, dir, length);
    rtcOccluded1(scene_, &context, &r);
    return r.tfar < 0.0f;
  }

  RTCDevice device_;
  RTCScene scene_;
};

}  // namespace lasyn
