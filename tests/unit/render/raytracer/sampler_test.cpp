#include "render/raytracer/sampler.hpp"

#include <gtest/gtest.h>

#include <set>

#include "core/error.hpp"
#include "render/raytracer/reconstruction_filter.hpp"

namespace lasyn {
namespace {

TEST(PixelSampler, SquareCountsPutOneSampleInEachStratum) {
  const int spp = 16;
  const PixelSampler sampler(1, 0, 5, 7, spp);
  for (int dimension : {0, 1, 5}) {
    std::set<int> strata;
    for (int s = 0; s < spp; ++s) {
      const Eigen::Vector2f u = sampler.get_2d(s, dimension);
      ASSERT_GE(u.minCoeff(), 0.0f);
      ASSERT_LT(u.maxCoeff(), 1.0f);
      strata.insert(static_cast<int>(u.x() * 4) + 4 * static_cast<int>(u.y() * 4));
    }
    EXPECT_EQ(strata.size(), 16u) << "dimension " << dimension;
  }
}

TEST(PixelSampler, OtherCountsUseDistinctStrata) {
  const int spp = 6;  // a 3 x 2 grid
  const PixelSampler sampler(1, 0, 0, 0, spp);
  std::set<int> strata;
  for (int s = 0; s < spp; ++s) {
    const Eigen::Vector2f u = sampler.get_2d(s, 2);
    strata.insert(static_cast<int>(u.x() * 3) + 3 * static_cast<int>(u.y() * 2));
  }
  EXPECT_EQ(strata.size(), 6u);
}

TEST(PixelSampler, IsAPureFunctionOfItsKey) {
  const PixelSampler a(3, 9, 10, 20, 4), b(3, 9, 10, 20, 4);
  EXPECT_EQ(a.get_2d(2, 3), b.get_2d(2, 3));
  const PixelSampler next_frame(3, 10, 10, 20, 4), next_pixel(3, 9, 11, 20, 4);
  EXPECT_NE(a.get_2d(2, 3), next_frame.get_2d(2, 3));
  EXPECT_NE(a.get_2d(2, 3), next_pixel.get_2d(2, 3));
  EXPECT_NE(a.get_2d(2, 3), a.get_2d(2, 4));
  EXPECT_THROW(PixelSampler(1, 0, 0, 0, 0), Error);
}

TEST(PixelSampler, IsUniformOverManyPixels) {
  // The mean and variance of one coordinate over many pixels: 1/2 and 1/12.
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (std::uint32_t x = 0; x < 200; ++x) {
    const PixelSampler sampler(1, 0, x, 3, 5);
    for (int s = 0; s < 5; ++s) {
      const double u = sampler.get_2d(s, 1).y();
      sum += u;
      sum2 += u * u;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.5, 0.02);
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12.0, 0.005);
}

TEST(PermuteIndex, IsAPermutation) {
  for (std::uint32_t count : {1u, 2u, 7u, 16u, 100u}) {
    std::set<std::uint32_t> seen;
    for (std::uint32_t i = 0; i < count; ++i) seen.insert(permute_index(i, count, 0x1234abcdULL));
    EXPECT_EQ(seen.size(), count);
    EXPECT_LT(*seen.rbegin(), count);
  }
}

TEST(ReconstructionFilter, BlackmanHarrisShape) {
  EXPECT_NEAR(filter_weight(0.0f), 1.0f, 1e-5f);  // a0 + a1 + a2 + a3
  EXPECT_NEAR(filter_weight(1.49f), 0.0f, 1e-3f);
  EXPECT_EQ(filter_weight(1.5f), 0.0f);
  EXPECT_FLOAT_EQ(filter_weight(0.7f), filter_weight(-0.7f));
  EXPECT_NEAR(filter_weight(0.75f), 0.35875f - 0.14128f, 1e-5f);  // t = 3/4: cos terms 0, -1, 0
}

}  // namespace
}  // namespace lasyn
