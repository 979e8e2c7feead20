#include "render/raytracer/tile_film.hpp"

#include "render/raytracer/reconstruction_filter.hpp"

namespace lasyn {
namespace {

constexpr int kApron = 1;  // ceil(kFilterRadius - 0.5): reach of a sample beyond its pixel
constexpr int kTaps = 2 * kApron + 1;  // pixels a sample can reach per axis

}  // namespace

TileFilm::TileFilm(int x0, int y0, int x1, int y1)
    : x0_(x0 - kApron),
      y0_(y0 - kApron),
      width_(x1 - x0 + 2 * kApron),
      height_(y1 - y0 + 2 * kApron),
      sums_(static_cast<std::size_t>(width_) * height_, Eigen::Vector4f::Zero()) {}

void TileFilm::splat(int x, int y, const Eigen::Vector2f& offset, const Eigen::Vector3f& radiance) {
  // Tap k reaches pixel x - 1 + k, whose centre is k - 0.5 - offset away from the sample.
  float wx[kTaps], wy[kTaps];
  for (int k = 0; k < kTaps; ++k) {
    wx[k] = filter_weight(static_cast<float>(k) - 0.5f - offset.x());
    wy[k] = filter_weight(static_cast<float>(k) - 0.5f - offset.y());
  }
  const Eigen::Vector4f value(radiance.x(), radiance.y(), radiance.z(), 1.0f);
  for (int j = 0; j < kTaps; ++j) {
    const int by = y - kApron + j - y0_;
    for (int i = 0; i < kTaps; ++i) {
      const int bx = x - kApron + i - x0_;
      sums_[static_cast<std::size_t>(by) * width_ + bx] += (wx[i] * wy[j]) * value;
    }
  }
}

void TileFilm::merge_into(int width, int height, std::vector<Eigen::Vector3f>& weighted_sum,
                          std::vector<float>& weight_sum) const {
  for (int by = 0; by < height_; ++by) {
    const int y = y0_ + by;
    if (y < 0 || y >= height) continue;
    for (int bx = 0; bx < width_; ++bx) {
      const int x = x0_ + bx;
      if (x < 0 || x >= width) continue;
      const Eigen::Vector4f& s = sums_[static_cast<std::size_t>(by) * width_ + bx];
      const std::size_t index = static_cast<std::size_t>(y) * width + x;
      weighted_sum[index] += s.head<3>();
      weight_sum[index] += s.w();
    }
  }
}

}  // namespace lasyn
