#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

namespace lasyn {

// One rendered frame before tone mapping: the beauty pass in linear radiance and the
// auxiliary buffers (AOVs) that guide the denoiser and go to compositing. Row-major from the
// top-left pixel; every buffer holds width * height entries.
struct FrameBuffers {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> beauty;  // linear RGB radiance
  std::vector<Eigen::Vector3f> albedo;  // first-hit surface albedo, linear RGB (background: 0)
  std::vector<Eigen::Vector3f> normal;  // first-hit shading normal, world space (background: 0)
  std::vector<float> depth;             // distance along the camera axis, cm (background: inf)
  // First-hit marker region: FaceRegion's index of the nearest marker on the face, -1 off it
  // or on the background.
  std::vector<std::int8_t> region;

  FrameBuffers() = default;
  FrameBuffers(int w, int h)
      : width(w),
        height(h),
        beauty(pixels(), Eigen::Vector3f::Zero()),
        albedo(pixels(), Eigen::Vector3f::Zero()),
        normal(pixels(), Eigen::Vector3f::Zero()),
        depth(pixels(), std::numeric_limits<float>::infinity()),
        region(pixels(), -1) {}

  std::size_t pixels() const { return static_cast<std::size_t>(width) * height; }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
};

// An 8-bit sRGB picture, RGB interleaved, row-major from the top-left pixel: what PNG files
// and the video encoder take.
struct Image8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // 3 * width * height
};

}  // namespace lasyn
