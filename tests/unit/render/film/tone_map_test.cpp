// The filmic tone map and the sRGB transfer function, against values worked out by hand from
// IEC 61966-2-1 and Narkowicz's ACES fit.
#include "render/film/tone_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace lasyn {
namespace {

TEST(Srgb, EncodesAtKnownPoints) {
  EXPECT_EQ(srgb_encode(0.0), 0.0);
  EXPECT_DOUBLE_EQ(srgb_encode(1.0), 1.0);
  EXPECT_NEAR(srgb_encode(0.0031308), 0.040449936, 1e-9);  // where the two pieces meet
  EXPECT_NEAR(srgb_encode(0.001), 0.01292, 1e-12);         // linear toe
  EXPECT_NEAR(srgb_encode(0.18), 0.461356129500, 1e-9);    // mid grey
  EXPECT_NEAR(srgb_encode(0.5), 0.735356983052, 1e-9);
  EXPECT_EQ(srgb_encode(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(srgb_encode(2.0), 1.0);
}

TEST(Srgb, DecodeInvertsEncode) {
  for (double v = 0; v <= 1.0; v += 1.0 / 64)
    EXPECT_NEAR(srgb_decode(srgb_encode(v)), v, 1e-12) << v;
  EXPECT_NEAR(srgb_decode(0.5), 0.214041140482, 1e-9);
}

TEST(Filmic, StartsAtZeroRisesAndSaturates) {
  EXPECT_EQ(filmic(0.0), 0.0);
  EXPECT_EQ(filmic(-3.0), 0.0);
  EXPECT_NEAR(filmic(1.0), 2.54 / 3.16, 1e-12);
  EXPECT_NEAR(filmic(0.18), 0.266898920389, 1e-9);
  double previous = 0;
  // Strictly rising until it reaches 1 near x = 7.24 (where 0.08 x^2 - 0.56 x - 0.14 = 0).
  for (double x = 1e-4; x < 7.2; x *= 1.05) {
    EXPECT_GT(filmic(x), previous) << x;
    previous = filmic(x);
  }
  EXPECT_EQ(filmic(7.3), 1.0);
  EXPECT_EQ(filmic(1e6), 1.0);
}

TEST(ToneMap, GivesKnownBytes) {
  const std::vector<Eigen::Vector3f> linear{{0, 0.001f, 0.18f}, {1, 4, 1e6f}, {-1, 0.18f, 0}};
  const Image8 image = tone_map(linear, 3, 1, 0.0);
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.height, 1);
  const std::vector<std::uint8_t> expected{0, 1, 141, 232, 252, 255, 0, 141, 0};
  EXPECT_EQ(image.rgb, expected);
}

TEST(ToneMap, OneStopIsTwiceTheLight) {
  std::vector<Eigen::Vector3f> linear, doubled;
  for (int i = 0; i < 200; ++i) {
    const float v = 0.0007f * static_cast<float>(i * i);
    linear.push_back({v, 0.5f * v, 0.25f * v});
    doubled.push_back(2 * linear.back());
  }
  EXPECT_EQ(tone_map(linear, 20, 10, 1.0).rgb, tone_map(doubled, 20, 10, 0.0).rgb);
  EXPECT_EQ(tone_map(doubled, 20, 10, -1.0).rgb, tone_map(linear, 20, 10, 0.0).rgb);
  // Brighter exposure never darkens a sample.
  const Image8 low = tone_map(linear, 20, 10, 0.0), high = tone_map(linear, 20, 10, 0.5);
  for (std::size_t i = 0; i < low.rgb.size(); ++i) EXPECT_GE(high.rgb[i], low.rgb[i]);
}

TEST(ToneMap, RejectsBadInput) {
  const std::vector<Eigen::Vector3f> four(4, Eigen::Vector3f::Zero());
  EXPECT_THROW(tone_map(four, 3, 1, 0.0), Error);
  EXPECT_THROW(tone_map(four, -2, -2, 0.0), Error);
  EXPECT_THROW(tone_map(four, 2, 2, std::nan("")), Error);
  std::vector<Eigen::Vector3f> infinite = four;
  infinite[3].y() = INFINITY;
  EXPECT_THROW(tone_map(infinite, 2, 2, 0.0), Error);
  EXPECT_TRUE(tone_map({}, 0, 0, 0.0).rgb.empty());
}

}  // namespace
}  // namespace lasyn
