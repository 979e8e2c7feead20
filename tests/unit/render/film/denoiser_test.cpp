// The guided à-trous denoiser on a synthetic frame with known ground truth: two surfaces meeting
// at a crease (different albedo and normal), smooth shading, a strip of background, and seeded
// noise whose spread grows with the signal as Monte Carlo noise does.
#include "render/film/denoiser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "render/film/image_quality.hpp"
#include "render/film/tone_map.hpp"

namespace lasyn {
namespace {

constexpr int kWidth = 128, kHeight = 96, kEdge = 64, kSky = 8;  // rows y < kSky: background

struct Scene {
  FrameBuffers noisy;
  std::vector<Eigen::Vector3f> truth;
};

// Noise: Gaussian with sd = relative_sd * truth (samples_per_pixel = 0), or the mean of that
// many exponential samples of mean truth (a lit-or-not estimator's heavy right tail).
Scene make_scene(double relative_sd, int samples_per_pixel, std::uint64_t seed) {
  Scene s{FrameBuffers(kWidth, kHeight), {}};
  s.truth.resize(s.noisy.pixels());
  Rng rng(seed);
  const Eigen::Vector3f albedo_left(0.8f, 0.5f, 0.4f), albedo_right(0.25f, 0.6f, 0.7f);
  const Eigen::Vector3f normal_right(std::sin(0.7f), 0.0f, std::cos(0.7f));
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const std::size_t i = s.noisy.index(x, y);
      if (y < kSky) {
        s.noisy.beauty[i] = s.truth[i] = Eigen::Vector3f(0.1f, 0.2f, 0.9f + 0.01f * x);
        continue;
      }
      const bool left = x < kEdge;
      const double u = double(x) / kWidth, v = double(y) / kHeight;
      const double shading = left ? 0.6 + 0.5 * u + 0.3 * v : 1.3 - 0.6 * v + 0.2 * u;
      s.noisy.albedo[i] = left ? albedo_left : albedo_right;
      s.noisy.normal[i] = left ? Eigen::Vector3f(0, 0, 1) : normal_right;
      s.noisy.depth[i] = left ? 50.0f : 50.0f + 0.08f * (x - kEdge);
      s.truth[i] = s.noisy.albedo[i] * static_cast<float>(shading);
      for (int c = 0; c < 3; ++c) {
        double value = 0;
        if (samples_per_pixel == 0) {
          value = s.truth[i][c] * (1 + relative_sd * rng.normal());
        } else {
          for (int k = 0; k < samples_per_pixel; ++k) value -= std::log(1 - rng.uniform());
          value *= s.truth[i][c] / samples_per_pixel;
        }
        s.noisy.beauty[i][c] = static_cast<float>(value);
      }
    }
  }
  return s;
}

// RMS error over the foreground pixels in columns [x0, x1).
double rmse(const std::vector<Eigen::Vector3f>& image, const Scene& s, int x0 = 0,
            int x1 = kWidth) {
  double sum = 0;
  int count = 0;
  for (int y = kSky; y < kHeight; ++y) {
    for (int x = x0; x < x1; ++x) {
      sum += (image[s.noisy.index(x, y)] - s.truth[s.noisy.index(x, y)]).squaredNorm();
      count += 3;
    }
  }
  return std::sqrt(sum / count);
}

TEST(Denoiser, RemovesMostOfTheGaussianNoise) {
  const Scene s = make_scene(0.3, 0, 1);
  const std::vector<Eigen::Vector3f> out = denoise(s.noisy);
  const double before = rmse(s.noisy.beauty, s), after = rmse(out, s);
  std::printf("Gaussian 30%%: RMSE %.4f -> %.4f (x%.1f)\n", before, after, before / after);
  EXPECT_NEAR(before, 0.3 * 0.55, 0.03);  // the noise is what it was made to be
  EXPECT_LT(after, before / 8);
}

TEST(Denoiser, RemovesMostOfMonteCarloLikeNoise) {
  const Scene s = make_scene(0, 4, 2);
  const std::vector<Eigen::Vector3f> out = denoise(s.noisy);
  const double before = rmse(s.noisy.beauty, s), after = rmse(out, s);
  std::printf("4 exponential samples: RMSE %.4f -> %.4f (x%.1f)\n", before, after, before / after);
  EXPECT_LT(after, before / 5);
  // The measure the benchmarks use, after tone mapping, against the noise-free frame.
  const double db = psnr(tone_map(out, kWidth, kHeight, 0), tone_map(s.truth, kWidth, kHeight, 0));
  const double db_noisy =
      psnr(tone_map(s.noisy.beauty, kWidth, kHeight, 0), tone_map(s.truth, kWidth, kHeight, 0));
  std::printf("PSNR %.1f dB -> %.1f dB\n", db_noisy, db);
  EXPECT_GT(db, 35);
}

TEST(Denoiser, DoesNotBlurAcrossTheCrease) {
  const Scene s = make_scene(0.3, 0, 3);
  const std::vector<Eigen::Vector3f> out = denoise(s.noisy);
  // The columns on either side of the crease are as clean as the rest of the frame ...
  const double before = rmse(s.noisy.beauty, s, kEdge - 1, kEdge + 1);
  const double after = rmse(out, s, kEdge - 1, kEdge + 1);
  std::printf("crease columns: RMSE %.4f -> %.4f\n", before, after);
  EXPECT_LT(after, before / 5);
  // ... and each pixel there stays on its own side: far nearer its truth than the other side's.
  for (int y = kSky; y < kHeight; ++y) {
    for (int x : {kEdge - 1, kEdge}) {
      const std::size_t i = s.noisy.index(x, y),
                        other = s.noisy.index(x == kEdge ? x - 1 : x + 1, y);
      const double step = (s.truth[i] - s.truth[other]).norm();
      EXPECT_LT((out[i] - s.truth[i]).norm(), 0.2 * step) << x << ", " << y;
    }
  }
}

TEST(Denoiser, LeavesTheBackgroundAlone) {
  const Scene s = make_scene(0.3, 0, 4);
  const std::vector<Eigen::Vector3f> out = denoise(s.noisy);
  for (std::size_t i = 0; i < s.noisy.pixels(); ++i) {
    if (std::isinf(s.noisy.depth[i])) {
      ASSERT_EQ(out[i], s.noisy.beauty[i]) << i;
    }
  }
  // The sky is bright blue; the surface under it must not have picked any up.
  EXPECT_LT(rmse(out, s, 0, kWidth), rmse(s.noisy.beauty, s) / 8);
}

// The filter works on the rectangle around the foreground, in buffers each thread keeps from one
// call to the next: a frame padded with background, between calls on other sizes, must come out
// the same to the bit, and one with no foreground at all untouched.
TEST(Denoiser, DependsOnlyOnTheForegroundAndNotOnEarlierFrames) {
  const Scene s = make_scene(0.3, 0, 8);
  const std::vector<Eigen::Vector3f> plain = denoise(s.noisy);
  constexpr int kPadX = 37, kPadY = 21;
  FrameBuffers padded(kWidth + 2 * kPadX, kHeight + kPadY);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const std::size_t from = s.noisy.index(x, y), to = padded.index(x + kPadX, y + kPadY);
      padded.beauty[to] = s.noisy.beauty[from];
      padded.albedo[to] = s.noisy.albedo[from];
      padded.normal[to] = s.noisy.normal[from];
      padded.depth[to] = s.noisy.depth[from];
    }
  }
  padded.beauty[0] = Eigen::Vector3f(5, 6, 7);
  const std::vector<Eigen::Vector3f> out = denoise(padded);
  ASSERT_EQ(out[0], padded.beauty[0]);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x)
      ASSERT_EQ(out[padded.index(x + kPadX, y + kPadY)], plain[s.noisy.index(x, y)])
          << x << ", " << y;
  }
  FrameBuffers sky(40, 30);
  sky.beauty.assign(sky.pixels(), Eigen::Vector3f(0.1f, 0.2f, 0.9f));
  EXPECT_EQ(denoise(sky), sky.beauty);
  EXPECT_TRUE(denoise(FrameBuffers(0, 0)).empty());
  EXPECT_EQ(denoise(s.noisy), plain);
}

TEST(Denoiser, IsTheSameForAnyThreadCount) {
  const Scene s = make_scene(0.3, 0, 5);
  DenoiserOptions one, two, many;
  one.threads = 1;
  two.threads = 2;
  many.threads = 7;
  const std::vector<Eigen::Vector3f> a = denoise(s.noisy, one);
  EXPECT_EQ(a, denoise(s.noisy, two));
  EXPECT_EQ(a, denoise(s.noisy, many));
  EXPECT_NE(a, s.noisy.beauty);
}

TEST(Denoiser, KeepsANoiseFreeFrame) {
  Scene s = make_scene(0.0, 0, 6);
  const std::vector<Eigen::Vector3f> out = denoise(s.noisy);
  // The symmetric kernel keeps linear shading; only the one-sided taps along the crease and the
  // sky may bend it, slightly.
  EXPECT_LT(rmse(out, s), 1e-3);
}

TEST(Denoiser, RejectsBadInput) {
  Scene s = make_scene(0.3, 0, 7);
  FrameBuffers short_depth = s.noisy;
  short_depth.depth.pop_back();
  EXPECT_THROW(denoise(short_depth), Error);
  FrameBuffers nan_beauty = s.noisy;
  nan_beauty.beauty[s.noisy.index(10, 50)].x() = std::nanf("");
  EXPECT_THROW(denoise(nan_beauty), Error);
  FrameBuffers nan_depth = s.noisy;
  nan_depth.depth[s.noisy.index(10, 50)] = std::nanf("");
  EXPECT_THROW(denoise(nan_depth), Error);
  DenoiserOptions bad;
  bad.iterations = 11;
  EXPECT_THROW(denoise(s.noisy, bad), Error);
  bad = {};
  bad.sigma_luminance = 0;
  EXPECT_THROW(denoise(s.noisy, bad), Error);
  // Background beauty is never read, so it may be anything.
  FrameBuffers nan_sky = s.noisy;
  nan_sky.beauty[0].x() = std::nanf("");
  EXPECT_NO_THROW(denoise(nan_sky));
}

}  // namespace
}  // namespace lasyn
