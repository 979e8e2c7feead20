#include "render/film/tone_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace lasyn {

double filmic(double linear) {
  const double x = std::max(linear, 0.0);
  return std::clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

double srgb_encode(double linear) {
  const double v = std::clamp(linear, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

double srgb_decode(double encoded) {
  const double v = std::clamp(encoded, 0.0, 1.0);
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

Image8 tone_map(const std::vector<Eigen::Vector3f>& linear, int width, int height,
                double exposure_stops) {
  if (width < 0 || height < 0) {
    throw Error(fmt::format("tone_map: negative image size {}x{}", width, height));
  }
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  if (linear.size() != pixels) {
    throw Error(fmt::format("tone_map: {} pixels for a {}x{} image", linear.size(), width, height));
  }
  if (!std::isfinite(exposure_stops)) throw Error("tone_map: exposure is not finite");
  const double scale = std::exp2(exposure_stops);
  Image8 image{width, height, std::vector<std::uint8_t>(3 * pixels)};
  for (std::size_t i = 0; i < pixels; ++i) {
    if (!linear[i].allFinite()) {
      throw Error(fmt::format("tone_map: pixel ({}, {}) is not finite", i % width, i / width));
    }
    for (int c = 0; c < 3; ++c) {
      const double encoded = srgb_encode(filmic(scale * linear[i][c]));
      image.rgb[3 * i + c] = static_cast<std::uint8_t>(std::floor(255.0 * encoded + 0.5));
    }
  }
  return image;
}

}  // namespace lasyn
