#pragma once

// A frame of the default head with its mouth open, and figures over the mouth's pixels: what
// mouth_light_test and mouth_light_bench share.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "face/marker_set.hpp"
#include "render/avatar/avatar_mesh.hpp"
#include "render/film/frame_buffers.hpp"
#include "render/rig/face_rig.hpp"
#include "tests/support/jaw_drop.hpp"

namespace lasyn::mouth_light {

// The jaw opened through the rig as render_test opens it (tests/support/jaw_drop.hpp).
inline RigFrame jaw_open_frame(double drop) {
  RigFrame frame;
  frame.marker_offsets = testing_support::jaw_drop_offsets(drop);
  return frame;
}

// Per vertex, FaceRegion::Mouth on the inside of the mouth alone (teeth, gums, tongue, cavity
// wall) and -1 elsewhere: given to a renderer instead of the rig's regions, its region AOV
// tells the pixels that look into the mouth from the lips and the skin around them, which the
// rig's mouth region holds too.
inline std::vector<std::int8_t> mouth_inside_regions(const AvatarMesh& mesh) {
  std::vector<std::int8_t> regions(mesh.vertex_count(), -1);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Material m = mesh.materials[t];
    if (!is_mouth_material(m) || m == Material::Lips) continue;
    for (int k = 0; k < 3; ++k) {
      regions[mesh.triangles[t][k]] = static_cast<std::int8_t>(FaceRegion::Mouth);
    }
  }
  return regions;
}

// The pixels whose region AOV is the mouth.
inline std::vector<bool> mouth_pixels(const FrameBuffers& frame) {
  std::vector<bool> mask(frame.pixels());
  for (std::size_t i = 0; i < mask.size(); ++i) {
    mask[i] = frame.region[i] == static_cast<std::int8_t>(FaceRegion::Mouth);
  }
  return mask;
}

// The Rec. 709 luminance of the linear beauty, averaged over the mask's pixels.
inline double mean_luminance(const FrameBuffers& frame, const std::vector<bool>& mask) {
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    const Eigen::Vector3f& c = frame.beauty[i];
    sum += 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z();
    ++count;
  }
  return count == 0 ? 0.0 : sum / static_cast<double>(count);
}

// PSNR (peak 255) over the three channels of the mask's pixels, as image_quality.hpp's psnr
// is over the whole picture.
inline double masked_psnr(const Image8& image, const Image8& reference,
                          const std::vector<bool>& mask) {
  double squared = 0;
  std::size_t samples = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      const double d = double(image.rgb[3 * i + c]) - double(reference.rgb[3 * i + c]);
      squared += d * d;
    }
    samples += 3;
  }
  if (squared == 0) return std::numeric_limits<double>::infinity();
  return 10 * std::log10(255.0 * 255.0 / (squared / static_cast<double>(samples)));
}

}  // namespace lasyn::mouth_light
