#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace lasyn {

// Stratified pixel sampling without sampler state. Every number is a hash of (seed, frame,
// pixel, sample, dimension), so no random state crosses pixels and a pixel's samples are the
// same whichever thread renders it, in whatever order.
//
// The `spp` samples of a pixel fill a grid of m x n strata of the unit square, m = ceil(sqrt
// spp), n = ceil(spp / m) (a perfect square gives sqrt(spp)^2 strata, one sample each). Each
// dimension (pixel position, each light's sample, the BSDF sample, the AO ray...) visits the
// strata in its own pseudo-random order, a hashed permutation, so that the dimensions are not
// correlated with each other while each stays stratified across the pixel's samples. When m * n
// exceeds spp the unused strata are a random subset, so every sample is still uniform on [0, 1)^2.
class PixelSampler {
 public:
  PixelSampler(std::uint64_t seed, std::uint64_t frame, std::uint32_t x, std::uint32_t y, int spp);

  // Sample `sample` (in [0, spp)) of dimension `dimension`, in [0, 1)^2.
  Eigen::Vector2f get_2d(int sample, int dimension) const;

 private:
  std::uint64_t pixel_key_;
  std::uint32_t strata_x_, strata_y_;
};

// A 64-bit avalanche mix (the splitmix64 finaliser) of `value` keyed by `key`.
std::uint64_t hash_mix(std::uint64_t key, std::uint64_t value);

// The element at position `index` of a pseudo-random permutation of [0, count) chosen by `key`
// (a bijective hash on the next power of two, cycle-walked back into range).
std::uint32_t permute_index(std::uint32_t index, std::uint32_t count, std::uint64_t key);

}  // namespace lasyn
