// PSNR and SSIM against closed forms and against an independent numpy/scipy implementation of
// Wang et al. 2004 run on the same pictures.
#include "render/film/image_quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::run_checked;
using testing_support::ScratchDir;

Image8 constant(int width, int height, std::uint8_t value) {
  return {width, height, std::vector<std::uint8_t>(3 * width * height, value)};
}

// A picture with smooth and sharp structure, and a degraded copy (noise and a shift of level).
Image8 pattern(int width, int height) {
  Image8 image = constant(width, height, 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
      image.rgb[i] = static_cast<std::uint8_t>(128 + 100 * std::sin(0.15 * x) * std::cos(0.1 * y));
      image.rgb[i + 1] = static_cast<std::uint8_t>(((x / 8 + y / 8) % 2) ? 200 : 40);
      image.rgb[i + 2] = static_cast<std::uint8_t>((x * 255) / width);
    }
  }
  return image;
}

Image8 degraded(const Image8& image, double sd, int offset, std::uint64_t seed) {
  Rng rng(seed);
  Image8 out = image;
  for (std::uint8_t& v : out.rgb) {
    const double value = std::round(v + offset + sd * rng.normal());
    v = static_cast<std::uint8_t>(std::clamp(value, 0.0, 255.0));
  }
  return out;
}

TEST(Psnr, MatchesClosedForms) {
  const Image8 a = constant(16, 12, 100);
  EXPECT_EQ(psnr(a, a), INFINITY);
  EXPECT_NEAR(psnr(constant(16, 12, 101), a), 20 * std::log10(255.0), 1e-12);  // MSE 1
  Image8 b = a;
  b.rgb[5] = 110;  // one sample of 576 off by 10: MSE 100 / 576
  EXPECT_NEAR(psnr(b, a), 10 * std::log10(255.0 * 255.0 * 576 / 100), 1e-12);
  EXPECT_EQ(psnr(b, a), psnr(a, b));
}

TEST(Ssim, MatchesClosedForms) {
  const Image8 a = pattern(40, 30);
  EXPECT_DOUBLE_EQ(ssim(a, a), 1.0);
  // Flat pictures: no variance, so SSIM is the luminance term (2ab + C1) / (a^2 + b^2 + C1).
  const double c1 = 2.55 * 2.55;
  EXPECT_NEAR(ssim(constant(20, 20, 100), constant(20, 20, 110)),
              (2 * 100 * 110 + c1) / (100 * 100 + 110 * 110 + c1), 1e-12);
  EXPECT_LT(ssim(degraded(a, 20, 0, 1), a), ssim(degraded(a, 5, 0, 1), a));
}

// The pictures as raw RGB bytes for the Python reference.
void write_raw(const fs::path& path, const Image8& image) {
  write_file(path, std::string(image.rgb.begin(), image.rgb.end()));
}

// argv: width height, then pairs of raw RGB files; prints "PSNR SSIM" per pair. The window is
// applied in 2-D (not separably) and the border cropped to the positions where it fits.
constexpr const char* kReference = R"(
import sys
import numpy as np
from scipy.ndimage import correlate
w, h = int(sys.argv[1]), int(sys.argv[2])
g = np.exp(-((np.arange(11) - 5.0) ** 2) / (2 * 1.5 ** 2))
win = np.outer(g, g)
win /= win.sum()
C1, C2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
def f(x):
    return correlate(x, win, mode="constant")[5:-5, 5:-5]
def load(name):
    return np.fromfile(name, np.uint8).reshape(h, w, 3).astype(np.float64)
for k in range(3, len(sys.argv), 2):
    a, b = load(sys.argv[k]), load(sys.argv[k + 1])
    psnr = 10 * np.log10(255.0 ** 2 / np.mean((a - b) ** 2))
    vals = []
    for c in range(3):
        x, y = a[:, :, c], b[:, :, c]
        mx, my = f(x), f(y)
        sxx, syy, sxy = f(x * x) - mx ** 2, f(y * y) - my ** 2, f(x * y) - mx * my
        m = ((2 * mx * my + C1) * (2 * sxy + C2)) / ((mx ** 2 + my ** 2 + C1) * (sxx + syy + C2))
        vals.append(m.mean())
    print("%.15g %.15g" % (psnr, np.mean(vals)))
)";

TEST(ImageQuality, AgreesWithNumpyScipy) {
  if (oracle_missing(missing_python_modules({"numpy", "scipy"}))) return;
  const ScratchDir scratch("image_quality");
  const fs::path& dir = scratch.path();
  write_file(dir / "reference.py", kReference);
  const Image8 reference = pattern(67, 45);
  write_raw(dir / "reference.rgb", reference);
  const std::vector<std::pair<double, int>> cases{{3, 0}, {12, 5}, {40, -20}};
  std::vector<Image8> images;
  std::string command = "/usr/bin/python3 " + (dir / "reference.py").string() + " 67 45";
  for (std::size_t k = 0; k < cases.size(); ++k) {
    images.push_back(degraded(reference, cases[k].first, cases[k].second, 7));
    const fs::path file = dir / ("image" + std::to_string(k) + ".rgb");
    write_raw(file, images.back());
    command += " " + file.string() + " " + (dir / "reference.rgb").string();
  }
  std::istringstream out(run_checked(command));
  for (std::size_t k = 0; k < cases.size(); ++k) {
    double their_psnr = 0, their_ssim = 0;
    out >> their_psnr >> their_ssim;
    ASSERT_TRUE(out) << "no numbers from the Python reference";
    const double our_psnr = psnr(images[k], reference), our_ssim = ssim(images[k], reference);
    EXPECT_NEAR(our_psnr, their_psnr, 1e-9) << k;
    EXPECT_NEAR(our_ssim, their_ssim, 1e-9) << k;
    std::printf("sd %g offset %d: PSNR %.4f dB, SSIM %.6f (scipy %.4f, %.6f)\n", cases[k].first,
                cases[k].second, our_psnr, our_ssim, their_psnr, their_ssim);
  }
}

TEST(ImageQuality, RejectsMismatchedOrTinyPictures) {
  EXPECT_THROW(psnr(constant(16, 12, 0), constant(12, 16, 0)), Error);
  EXPECT_THROW(ssim(constant(16, 12, 0), constant(16, 13, 0)), Error);
  Image8 torn = constant(16, 12, 0);
  torn.rgb.pop_back();
  EXPECT_THROW(psnr(torn, constant(16, 12, 0)), Error);
  EXPECT_THROW(ssim(constant(16, 12, 0), torn), Error);
  EXPECT_THROW(ssim(constant(10, 40, 0), constant(10, 40, 0)), Error);
  EXPECT_THROW(psnr(constant(0, 0, 0), constant(0, 0, 0)), Error);
}

}  // namespace
}  // namespace lasyn
