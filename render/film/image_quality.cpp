#include "render/film/image_quality.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace lasyn {
namespace {

constexpr int kWindow = 11;
constexpr double kSigma = 1.5;

std::string size_text(const Image8& image) {
  return fmt::format("{}x{}", image.width, image.height);
}

void check_pair(const char* what, const Image8& image, const Image8& reference) {
  for (const Image8* p : {&image, &reference}) {
    if (p->width < 0 || p->height < 0 ||
        p->rgb.size() != 3 * static_cast<std::size_t>(p->width) * p->height) {
      throw Error(fmt::format("{}: a {} image holds {} bytes", what, size_text(*p), p->rgb.size()));
    }
  }
  if (image.width != reference.width || image.height != reference.height) {
    throw Error(std::string(what) + ": image is " + size_text(image) + ", reference " +
                size_text(reference));
  }
}

std::array<double, kWindow> gaussian_window() {
  std::array<double, kWindow> w;
  double sum = 0;
  for (int i = 0; i < kWindow; ++i) {
    const double d = i - kWindow / 2;
    w[i] = std::exp(-d * d / (2 * kSigma * kSigma));
    sum += w[i];
  }
  for (double& v : w) v /= sum;
  return w;
}

// One channel as doubles, width * height.
using Plane = std::vector<double>;

// The separable 11 x 11 Gaussian in "valid" mode: (w - 10) x (h - 10) results.
Plane blur_valid(const Plane& in, int width, int height) {
  static const std::array<double, kWindow> w = gaussian_window();
  const int ow = width - kWindow + 1, oh = height - kWindow + 1;
  Plane rows(static_cast<std::size_t>(ow) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int k = 0; k < kWindow; ++k) s += w[k] * in[static_cast<std::size_t>(y) * width + x + k];
      rows[static_cast<std::size_t>(y) * ow + x] = s;
    }
  }
  Plane out(static_cast<std::size_t>(ow) * oh);
  for (int y = 0; y < oh; ++y) {
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int k = 0; k < kWindow; ++k) s += w[k] * rows[static_cast<std::size_t>(y + k) * ow + x];
      out[static_cast<std::size_t>(y) * ow + x] = s;
    }
  }
  return out;
}

double channel_ssim(const Image8& a, const Image8& b, int channel) {
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  Plane x(n), y(n), xx(n), yy(n), xy(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = a.rgb[3 * i + channel];
    y[i] = b.rgb[3 * i + channel];
    xx[i] = x[i] * x[i];
    yy[i] = y[i] * y[i];
    xy[i] = x[i] * y[i];
  }
  const Plane mx = blur_valid(x, a.width, a.height), my = blur_valid(y, a.width, a.height);
  const Plane mxx = blur_valid(xx, a.width, a.height), myy = blur_valid(yy, a.width, a.height);
  const Plane mxy = blur_valid(xy, a.width, a.height);
  constexpr double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  double sum = 0;
  for (std::size_t i = 0; i < mx.size(); ++i) {
    const double vx = mxx[i] - mx[i] * mx[i], vy = myy[i] - my[i] * my[i];
    const double cxy = mxy[i] - mx[i] * my[i];
    sum += (2 * mx[i] * my[i] + c1) * (2 * cxy + c2) /
           ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
  }
  return sum / static_cast<double>(mx.size());
}

}  // namespace

double psnr(const Image8& image, const Image8& reference) {
  check_pair("psnr", image, reference);
  if (image.rgb.empty()) throw Error("psnr: the images are empty");
  double squared = 0;
  for (std::size_t i = 0; i < image.rgb.size(); ++i) {
    const double d = static_cast<double>(image.rgb[i]) - reference.rgb[i];
    squared += d * d;
  }
  if (squared == 0) return std::numeric_limits<double>::infinity();
  const double mse = squared / static_cast<double>(image.rgb.size());
  return 10 * std::log10(255.0 * 255.0 / mse);
}

double ssim(const Image8& image, const Image8& reference) {
  check_pair("ssim", image, reference);
  if (image.width < kWindow || image.height < kWindow) {
    throw Error("ssim: a " + size_text(image) + " image is smaller than the 11x11 window");
  }
  double sum = 0;
  for (int c = 0; c < 3; ++c) sum += channel_ssim(image, reference, c);
  return sum / 3;
}

}  // namespace lasyn
