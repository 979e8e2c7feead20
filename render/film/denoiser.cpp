#include "film/denoiser.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace lasyn {
namespace {

const Eigen::Vector3f kLuma(0.2126f, 0.7152f, 0.0722f);
constexpr std::array<float, 5> kB3{1 / 16.0f, 4 / 16.0f, 6 / 16.0f, 4 / 16.0f, 1 / 16.0f};
constexpr std::array<float, 3> kBinomial{0.25f, 0.5f, 0.25f};

// What the edge-stopping functions look at, per pixel.
struct Guide {
  int width = 0, height = 0;
  std::vector<unsigned char> foreground;
  std::vector<Eigen::Vector3f> normal;  // unit, or zero where the renderer gave none
  std::vector<float> depth;
  std::vector<Eigen::Vector2f> gradient;  // screen-space depth gradient, cm per pixel

  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
};

std::string pixel_text(int width, std::size_t i) {
  return "(" + std::to_string(i % width) + ", " + std::to_string(i / width) + ")";
}

void check_settings(const DenoiserSettings& s) {
  auto positive = [](float v) { return std::isfinite(v) && v > 0; };
  if (s.iterations < 0 || s.iterations > 10)
    throw Error("denoise: iterations " + std::to_string(s.iterations) + " outside 0..10");
  if (s.variance_radius < 1 || s.variance_radius > 8)
    throw Error("denoise: variance_radius " + std::to_string(s.variance_radius) + " outside 1..8");
  if (!positive(s.sigma_normal) || !positive(s.sigma_depth) || !positive(s.sigma_luminance) ||
      !positive(s.albedo_floor))
    throw Error("denoise: sigmas and albedo_floor must be positive and finite");
}

void check_frame(const FrameBuffers& f) {
  if (f.width < 0 || f.height < 0) throw Error("denoise: negative frame size");
  const std::size_t n = f.pixels();
  if (f.beauty.size() != n || f.albedo.size() != n || f.normal.size() != n || f.depth.size() != n ||
      f.region.size() != n) {
    throw Error("denoise: a buffer's size differs from the frame's " + std::to_string(f.width) +
                "x" + std::to_string(f.height) + " pixels");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const float z = f.depth[i];
    if (!(z > 0))
      throw Error("denoise: depth at pixel " + pixel_text(f.width, i) + " is not positive");
    if (std::isinf(z)) continue;
    if (!f.beauty[i].allFinite() || !f.albedo[i].allFinite() || !f.normal[i].allFinite())
      throw Error("denoise: pixel " + pixel_text(f.width, i) + " is not finite");
  }
}

// The one-sided depth difference of smaller magnitude along one axis (0 with no neighbour):
// at a silhouette one side jumps to another surface, the other still follows this one.
float depth_slope(const Guide& g, int x, int y, int dx, int dy) {
  const float z = g.depth[g.index(x, y)];
  float best = 0;
  bool found = false;
  for (int side : {-1, 1}) {
    const int qx = x + side * dx, qy = y + side * dy;
    if (!g.inside(qx, qy) || !g.foreground[g.index(qx, qy)]) continue;
    const float slope = side * (g.depth[g.index(qx, qy)] - z);
    if (!found || std::abs(slope) < std::abs(best)) best = slope;
    found = true;
  }
  return best;
}

Guide guide_of(const FrameBuffers& f) {
  Guide g;
  g.width = f.width;
  g.height = f.height;
  g.depth = f.depth;
  g.foreground.resize(f.pixels());
  g.normal.resize(f.pixels());
  g.gradient.assign(f.pixels(), Eigen::Vector2f::Zero());
  for (std::size_t i = 0; i < f.pixels(); ++i) {
    g.foreground[i] = std::isfinite(f.depth[i]);
    const float length = f.normal[i].norm();
    g.normal[i] = length > 0 ? Eigen::Vector3f(f.normal[i] / length) : Eigen::Vector3f::Zero();
  }
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (!g.foreground[g.index(x, y)]) continue;
      g.gradient[g.index(x, y)] = {depth_slope(g, x, y, 1, 0), depth_slope(g, x, y, 0, 1)};
    }
  }
  return g;
}

// max(0, n_p . n_q)^sigma_normal * exp(-depth term) for the tap q = p + (dx, dy).
float geometric_weight(const Guide& g, const DenoiserSettings& s, std::size_t p, std::size_t q,
                       int dx, int dy) {
  const float cosine = std::max(0.0f, g.normal[p].dot(g.normal[q]));
  const float predicted =
      std::abs(g.gradient[p].dot(Eigen::Vector2f(static_cast<float>(dx), static_cast<float>(dy))));
  const float depth_term =
      std::abs(g.depth[p] - g.depth[q]) / (s.sigma_depth * predicted + 1e-3f * g.depth[p]);
  return std::pow(cosine, s.sigma_normal) * std::exp(-depth_term);
}

// Unbiased weighted variance of the luminance around each pixel, among its own surface.
std::vector<float> estimate_variance(const Guide& g, const DenoiserSettings& s,
                                     const std::vector<Eigen::Vector3f>& irradiance) {
  std::vector<float> variance(irradiance.size(), 0.0f);
  const int r = s.variance_radius;
  parallel_for(
      g.height,
      [&](std::size_t row) {
        const int y = static_cast<int>(row);
        for (int x = 0; x < g.width; ++x) {
          const std::size_t p = g.index(x, y);
          if (!g.foreground[p]) continue;
          double w_sum = 0, w2_sum = 0, l_sum = 0, l2_sum = 0;
          for (int dy = -r; dy <= r; ++dy) {
            for (int dx = -r; dx <= r; ++dx) {
              if (!g.inside(x + dx, y + dy)) continue;
              const std::size_t q = g.index(x + dx, y + dy);
              if (!g.foreground[q]) continue;
              const double w = q == p ? 1.0 : geometric_weight(g, s, p, q, dx, dy);
              const double l = kLuma.dot(irradiance[q]);
              w_sum += w;
              w2_sum += w * w;
              l_sum += w * l;
              l2_sum += w * l * l;
            }
          }
          const double mean = l_sum / w_sum;
          const double spread = 1 - w2_sum / (w_sum * w_sum);
          if (spread > 1e-6)
            variance[p] = static_cast<float>(std::max(0.0, l2_sum / w_sum - mean * mean) / spread);
        }
      },
      s.threads);
  return variance;
}

// The variance the luminance test uses: a 3 x 3 binomial blur over the foreground, which
// steadies the noisy per-pixel estimate.
std::vector<float> blur_variance(const Guide& g, const DenoiserSettings& s,
                                 const std::vector<float>& variance) {
  std::vector<float> blurred(variance.size(), 0.0f);
  parallel_for(
      g.height,
      [&](std::size_t row) {
        const int y = static_cast<int>(row);
        for (int x = 0; x < g.width; ++x) {
          if (!g.foreground[g.index(x, y)]) continue;
          float sum = 0, weight = 0;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              if (!g.inside(x + dx, y + dy) || !g.foreground[g.index(x + dx, y + dy)]) continue;
              const float w = kBinomial[dx + 1] * kBinomial[dy + 1];
              sum += w * variance[g.index(x + dx, y + dy)];
              weight += w;
            }
          }
          blurred[g.index(x, y)] = sum / weight;
        }
      },
      s.threads);
  return blurred;
}

struct Signal {
  std::vector<Eigen::Vector3f> colour;  // demodulated irradiance
  std::vector<float> variance;          // of its luminance
};

// One à-trous pass with taps `step` pixels apart.
Signal atrous_pass(const Guide& g, const DenoiserSettings& s, int step, const Signal& in) {
  const std::vector<float> stop_variance = blur_variance(g, s, in.variance);
  Signal out{in.colour, in.variance};
  parallel_for(
      g.height,
      [&](std::size_t row) {
        const int y = static_cast<int>(row);
        for (int x = 0; x < g.width; ++x) {
          const std::size_t p = g.index(x, y);
          if (!g.foreground[p]) continue;
          const float l_p = kLuma.dot(in.colour[p]);
          const float l_scale = s.sigma_luminance * std::sqrt(stop_variance[p]) + 1e-10f;
          Eigen::Vector3f c_sum = Eigen::Vector3f::Zero();
          float w_sum = 0, v_sum = 0;
          for (int j = -2; j <= 2; ++j) {
            for (int i = -2; i <= 2; ++i) {
              const int dx = i * step, dy = j * step;
              if (!g.inside(x + dx, y + dy)) continue;
              const std::size_t q = g.index(x + dx, y + dy);
              if (!g.foreground[q]) continue;
              float w = kB3[i + 2] * kB3[j + 2];
              if (q != p) {
                const float l_term = std::abs(l_p - kLuma.dot(in.colour[q])) / l_scale;
                w *= geometric_weight(g, s, p, q, dx, dy) * std::exp(-l_term);
              }
              c_sum += w * in.colour[q];
              v_sum += w * w * in.variance[q];
              w_sum += w;
            }
          }
          out.colour[p] = c_sum / w_sum;
          out.variance[p] = v_sum / (w_sum * w_sum);
        }
      },
      s.threads);
  return out;
}

}  // namespace

std::vector<Eigen::Vector3f> denoise(const FrameBuffers& frame, const DenoiserSettings& settings) {
  check_settings(settings);
  check_frame(frame);
  const Guide guide = guide_of(frame);
  std::vector<Eigen::Vector3f> modulation(frame.pixels());
  Signal signal{std::vector<Eigen::Vector3f>(frame.pixels()), {}};
  for (std::size_t i = 0; i < frame.pixels(); ++i) {
    modulation[i] = frame.albedo[i].cwiseMax(settings.albedo_floor);
    signal.colour[i] = frame.beauty[i].cwiseQuotient(modulation[i]);
  }
  signal.variance = estimate_variance(guide, settings, signal.colour);
  for (int k = 0; k < settings.iterations; ++k)
    signal = atrous_pass(guide, settings, 1 << k, signal);
  std::vector<Eigen::Vector3f> result = frame.beauty;
  for (std::size_t i = 0; i < frame.pixels(); ++i) {
    if (guide.foreground[i]) result[i] = signal.colour[i].cwiseProduct(modulation[i]);
  }
  return result;
}

}  // namespace lasyn
