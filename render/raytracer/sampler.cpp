#include "render/raytracer/sampler.hpp"

#include <bit>
#include <cmath>

#include "core/error.hpp"

namespace lasyn {

std::uint64_t hash_mix(std::uint64_t key, std::uint64_t value) {
  std::uint64_t z = key ^ (value + 0x9e3779b97f4a7c15ULL + (key << 6) + (key >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint32_t permute_index(std::uint32_t index, std::uint32_t count, std::uint64_t key) {
  if (count <= 1) return 0;
  const std::uint32_t mask = std::bit_ceil(count) - 1;
  const auto k0 = static_cast<std::uint32_t>(key);
  const auto k1 = static_cast<std::uint32_t>(key >> 32);
  // Every step is invertible on the masked bits (odd multiply, xor-shift right, add), so the
  // whole map is a bijection of [0, mask]: walking it from an in-range value must come back
  // into range.
  std::uint32_t x = index;
  do {
    x ^= k0;
    x = (x * (k1 | 1u)) & mask;
    x ^= (x & mask) >> 3;
    x = (x + (k0 >> 7)) & mask;
    x ^= x >> 5;
    x = (x * 0x2c1b3c6du) & mask;
    x ^= x >> 2;
  } while (x >= count);
  return x;
}

namespace {

float unit_float(std::uint64_t bits) {  // the top 24 bits, so the result is exactly < 1
  return static_cast<float>(bits >> 40) * (1.0f / 16777216.0f);
}

}  // namespace

PixelSampler::PixelSampler(std::uint64_t seed, std::uint64_t frame, std::uint32_t x,
                           std::uint32_t y, int spp) {
  if (spp < 1) throw Error("pixel sampler: samples per pixel must be positive");
  pixel_key_ = hash_mix(hash_mix(hash_mix(seed, frame), x), y);
  strata_x_ = static_cast<std::uint32_t>(std::ceil(std::sqrt(static_cast<double>(spp))));
  strata_y_ = (static_cast<std::uint32_t>(spp) + strata_x_ - 1) / strata_x_;
}

Eigen::Vector2f PixelSampler::get_2d(int sample, int dimension) const {
  const std::uint64_t dimension_key = hash_mix(pixel_key_, static_cast<std::uint64_t>(dimension));
  const std::uint32_t stratum =
      permute_index(static_cast<std::uint32_t>(sample), strata_x_ * strata_y_, dimension_key);
  const std::uint64_t jitter = hash_mix(dimension_key, 0x5bd1e995ULL + sample);
  const float jx = unit_float(jitter);
  const float jy = unit_float(hash_mix(jitter, 1));
  // Rounding could carry (stratum + 0.99999994) / n up to 1: keep the half-open interval.
  const float sx =
      std::min((static_cast<float>(stratum % strata_x_) + jx) / strata_x_, 0x1.fffffep-1f);
  const float sy =
      std::min((static_cast<float>(stratum / strata_x_) + jy) / strata_y_, 0x1.fffffep-1f);
  return {sx, sy};
}

}  // namespace lasyn
