#include "render/film/denoiser.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace lasyn {
namespace {

constexpr float kLumaR = 0.2126f, kLumaG = 0.7152f, kLumaB = 0.0722f;
constexpr std::array<float, 5> kB3{1 / 16.0f, 4 / 16.0f, 6 / 16.0f, 4 / 16.0f, 1 / 16.0f};
constexpr std::array<float, 3> kBinomial{0.25f, 0.5f, 0.25f};
// Rows per parallel work item: enough to amortise the scratch rows, few enough to balance.
constexpr int kBlockRows = 16;

// exp(x) for x <= 0 within about 2e-7 relative; 0 where it would be below 2^-126, 1 for x >= 0
// (NaN: either). Plain float arithmetic, so that the tap loops vectorise (std::exp does not) and
// every build computes the same weights whatever the thread count. x is clamped to [-100, 0] on
// its bits, with integer min/max only: GCC keeps those branch-free, whereas float comparisons
// (which may trap) it turns into branches.
inline float exp_nonpositive(float argument) {
  const std::int32_t bits = std::bit_cast<std::int32_t>(argument);
  const std::int32_t magnitude = std::min(bits & 0x7fffffff, 0x42c80000) & (bits >> 31);
  const float x = -std::bit_cast<float>(magnitude);
  // x = k ln 2 + r with k = round(x / ln 2) (x <= 0: truncation after subtracting 1/2), then
  // exp(r) by its Taylor series to r^6, |r| <= ln 2 / 2; ln 2 in two parts keeps r exact.
  const int k = static_cast<int>(x * 1.44269504f - 0.5f);
  const float kf = static_cast<float>(k);
  const float r = (x - kf * 0.693145751953125f) - kf * 1.428606765330187e-6f;
  const float series =
      1 +
      r * (1 + r * (1 / 2.0f + r * (1 / 6.0f + r * (1 / 24.0f + r * (1 / 120.0f + r / 720.0f)))));
  const std::uint32_t scale = static_cast<std::uint32_t>(std::max(k + 127, 0)) << 23;
  return series * std::bit_cast<float>(scale);
}

// ln(c) for c > 0 within about 1e-7 absolute near 1; c below 1e-30 (0, negative) gives ln(1e-30).
// c = 2^e m with m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s) = 2 (s + s^3/3 + ...),
// s = (m - 1) / (m + 1), |s| <= 0.172, so the series to s^9 suffices. m is chosen on the
// mantissa's bits (0x3504f3: those of sqrt(2)) by integer arithmetic, again to stay branch-free.
inline float log_positive(float c) {
  const std::uint32_t bits =
      static_cast<std::uint32_t>(std::max(std::bit_cast<std::int32_t>(c), 0x0da24260));
  const std::uint32_t mantissa = bits & 0x007fffffu;
  const std::uint32_t high = (mantissa + (0x00800000u - 0x003504f4u)) >> 23;  // m >= sqrt(2)
  const float m = std::bit_cast<float>(mantissa | (0x3f800000u - (high << 23)));
  const int e = static_cast<int>((bits >> 23) + high) - 127;
  const float s = (m - 1) / (m + 1), s2 = s * s;
  const float series =
      2 * s * (1 + s2 * (1 / 3.0f + s2 * (1 / 5.0f + s2 * (1 / 7.0f + s2 / 9.0f))));
  return static_cast<float>(e) * 0.693147181f + series;
}

// What the edge-stopping functions look at, per pixel, as contiguous float planes over the
// smallest rectangle of the frame that holds its foreground (all the filter touches): fresh memory
// is slow to fault in, so a small object should not pay for a large frame. Background pixels hold
// zeros (their normal of length 0 gives every tap onto them weight 0 as well).
struct Guide {
  int left = 0, top = 0;          // the rectangle's corner in the frame
  int width = 0, height = 0;      // its size
  std::vector<float> foreground;  // 1 or 0
  std::vector<float> nx, ny, nz;  // unit, or zero where the renderer gave none
  std::vector<float> depth;
  std::vector<float> tolerance_x, tolerance_y;  // sigma_depth * grad z, cm per pixel
  // Each row's foreground lies in the columns [row_begin, row_end) (empty: width, 0).
  std::vector<int> row_begin, row_end;

  std::size_t pixels() const { return static_cast<std::size_t>(width) * height; }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
};

// The demodulated irradiance and the variance of its luminance, over the guide's rectangle; 0 on
// the background.
struct Signal {
  std::vector<float> r, g, b, variance;
  void reset(std::size_t n) {
    for (auto* plane : {&r, &g, &b, &variance}) plane->assign(n, 0.0f);
  }
};

// Per-pixel inputs of one à-trous pass: the luminance and the luminance test's scale
// 1 / (sigma_luminance sqrt(G3x3 * var) + 1e-10), where the 3 x 3 binomial blur over the
// foreground steadies the noisy per-pixel variance.
struct PassInput {
  std::vector<float> luminance, scale;
};

std::string pixel_text(int width, std::size_t i) {
  return fmt::format("({}, {})", i % width, i / width);
}

void check_settings(const DenoiserOptions& s) {
  auto positive = [](float v) { return std::isfinite(v) && v > 0; };
  if (s.iterations < 0 || s.iterations > 10)
    throw Error(fmt::format("denoise: iterations {} outside 0..10", s.iterations));
  if (s.variance_radius < 1 || s.variance_radius > 8)
    throw Error(fmt::format("denoise: variance_radius {} outside 1..8", s.variance_radius));
  if (!positive(s.sigma_normal) || !positive(s.sigma_depth) || !positive(s.sigma_luminance) ||
      !positive(s.albedo_floor))
    throw Error("denoise: sigmas and albedo_floor must be positive and finite");
}

void check_frame(const FrameBuffers& f) {
  if (f.width < 0 || f.height < 0) throw Error("denoise: negative frame size");
  const std::size_t n = f.pixels();
  if (f.beauty.size() != n || f.albedo.size() != n || f.normal.size() != n || f.depth.size() != n ||
      f.region.size() != n) {
    throw Error(fmt::format("denoise: a buffer's size differs from the frame's {}x{} pixels",
                            f.width, f.height));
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

// Runs body(y0, y1) over blocks of rows [y0, y1) on the settings' threads.
template <typename Body>
void for_row_blocks(int height, unsigned threads, const Body& body) {
  const int blocks = (height + kBlockRows - 1) / kBlockRows;
  parallel_for(
      static_cast<std::size_t>(blocks),
      [&](std::size_t block) {
        const int y0 = static_cast<int>(block) * kBlockRows;
        body(y0, std::min(height, y0 + kBlockRows));
      },
      threads);
}

// The one-sided depth difference of smaller magnitude along one axis (0 with no neighbour):
// at a silhouette one side jumps to another surface, the other still follows this one.
float depth_slope(const FrameBuffers& f, int x, int y, int dx, int dy) {
  const float z = f.depth[f.index(x, y)];
  float best = 0;
  bool found = false;
  for (int side : {-1, 1}) {
    const int qx = x + side * dx, qy = y + side * dy;
    if (qx < 0 || qy < 0 || qx >= f.width || qy >= f.height) continue;
    const float z_q = f.depth[f.index(qx, qy)];
    if (std::isinf(z_q)) continue;
    const float slope = side * (z_q - z);
    if (!found || std::abs(slope) < std::abs(best)) best = slope;
    found = true;
  }
  return best;
}

// The rectangle [left, right) x [top, bottom) around the frame's foreground (empty: 0 x 0).
void crop_to_foreground(const FrameBuffers& f, Guide& g) {
  int left = f.width, right = 0, top = f.height, bottom = 0;
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      if (std::isinf(f.depth[f.index(x, y)])) continue;
      left = std::min(left, x);
      right = std::max(right, x + 1);
      top = std::min(top, y);
      bottom = y + 1;
    }
  }
  g.left = left < right ? left : 0;
  g.top = top < bottom ? top : 0;
  g.width = std::max(0, right - left);
  g.height = std::max(0, bottom - top);
}

void fill_guide(const FrameBuffers& f, const DenoiserOptions& s, Guide& g) {
  crop_to_foreground(f, g);
  for (auto* plane : {&g.foreground, &g.nx, &g.ny, &g.nz, &g.depth, &g.tolerance_x, &g.tolerance_y})
    plane->assign(g.pixels(), 0.0f);
  g.row_begin.assign(g.height, g.width);
  g.row_end.assign(g.height, 0);
  for_row_blocks(g.height, s.threads, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const int fx = x + g.left, fy = y + g.top;
        const std::size_t i = g.index(x, y), fi = f.index(fx, fy);
        if (std::isinf(f.depth[fi])) continue;
        g.row_begin[y] = std::min(g.row_begin[y], x);
        g.row_end[y] = x + 1;
        g.foreground[i] = 1;
        const float length = f.normal[fi].norm();
        if (length > 0) {
          g.nx[i] = f.normal[fi].x() / length;
          g.ny[i] = f.normal[fi].y() / length;
          g.nz[i] = f.normal[fi].z() / length;
        }
        g.depth[i] = f.depth[fi];
        g.tolerance_x[i] = s.sigma_depth * depth_slope(f, fx, fy, 1, 0);
        g.tolerance_y[i] = s.sigma_depth * depth_slope(f, fx, fy, 0, 1);
      }
    }
  });
}

// The columns [x0, x1) of row y where both p and its tap q = p + (dx, dy) lie within their rows'
// foreground: elsewhere the tap has no weight or p no use. Empty when row y + dy is outside.
std::pair<int, int> tap_span(const Guide& g, int y, int dx, int dy) {
  const int qy = y + dy;
  if (qy < 0 || qy >= g.height) return {0, 0};
  return {std::max(g.row_begin[y], g.row_begin[qy] - dx),
          std::min(g.row_end[y], g.row_end[qy] - dx)};
}

// -ln of the geometric weight max(0, n_p . n_q)^sigma_normal exp(-depth term) of the tap
// q = p + offset, (dx, dy) pixels away, for the n pixels p = p0 ... p0 + n - 1. The row loops
// write through __restrict pointers: without them GCC gives up vectorising them over the many
// possible overlaps. The weights are stored rather than fused into their use, which GCC would
// not vectorise.
void geometric_exponents(const Guide& g, float sigma_normal, std::size_t p0, std::ptrdiff_t offset,
                         float dx, float dy, int n, float* __restrict out) {
  const float* nx = g.nx.data() + p0;
  const float* ny = g.ny.data() + p0;
  const float* nz = g.nz.data() + p0;
  const float* z = g.depth.data() + p0;
  const float* tx = g.tolerance_x.data() + p0;
  const float* ty = g.tolerance_y.data() + p0;
  for (int x = 0; x < n; ++x) {
    const float cosine = nx[x] * nx[x + offset] + ny[x] * ny[x + offset] + nz[x] * nz[x + offset];
    const float tolerance = std::abs(tx[x] * dx + ty[x] * dy) + 1e-3f * z[x];
    out[x] = std::abs(z[x] - z[x + offset]) / tolerance - sigma_normal * log_positive(cosine);
  }
}

// Visits the taps (i, j) != (0, 0) of row y, (dx, dy) = step (i, j) pixels away, in a fixed order
// with the columns they apply to: visit(i, j, dx, dy, x0, x1, index(x0, y), offset of q from p).
template <typename Visit>
void for_taps(const Guide& g, int y, int radius, int step, const Visit& visit) {
  for (int j = -radius; j <= radius; ++j) {
    for (int i = -radius; i <= radius; ++i) {
      if (i == 0 && j == 0) continue;
      const int dx = i * step, dy = j * step;
      const auto [x0, x1] = tap_span(g, y, dx, dy);
      if (x1 <= x0) continue;
      visit(i, j, dx, dy, x0, x1, g.index(x0, y), static_cast<std::ptrdiff_t>(dy) * g.width + dx);
    }
  }
}

// One row's sums over the foreground of each pixel's (2 radius + 1)^2 neighbourhood, weighted by
// the geometric terms, of the luminance relative to the centre's (which keeps float precise).
void add_variance_tap(const Guide& g, const std::vector<float>& luminance, std::size_t p0,
                      std::ptrdiff_t offset, int n, const float* exponent, float* __restrict w,
                      float* __restrict w2, float* __restrict d, float* __restrict d2) {
  const float* fg = g.foreground.data() + p0;
  const float* l = luminance.data() + p0;
  for (int x = 0; x < n; ++x) {
    const float weight = fg[x + offset] * exp_nonpositive(-exponent[x]);
    const float diff = l[x + offset] - l[x];
    w[x] += weight;
    w2[x] += weight * weight;
    d[x] += weight * diff;
    d2[x] += weight * diff * diff;
  }
}

// Unbiased weighted variance of the luminance around each pixel, among its own surface.
void estimate_variance(const Guide& g, const DenoiserOptions& s,
                       const std::vector<float>& luminance, std::vector<float>& variance) {
  for_row_blocks(g.height, s.threads, [&](int y0, int y1) {
    std::vector<float> exponent(g.width), w(g.width), w2(g.width), d(g.width), d2(g.width);
    for (int y = y0; y < y1; ++y) {
      std::fill(w.begin(), w.end(), 1.0f);  // the centre's own weight
      std::fill(w2.begin(), w2.end(), 1.0f);
      std::fill(d.begin(), d.end(), 0.0f);
      std::fill(d2.begin(), d2.end(), 0.0f);
      for_taps(g, y, s.variance_radius, 1,
               [&](int, int, int dx, int dy, int x0, int x1, std::size_t p0, std::ptrdiff_t q) {
                 geometric_exponents(g, s.sigma_normal, p0, q, static_cast<float>(dx),
                                     static_cast<float>(dy), x1 - x0, exponent.data());
                 add_variance_tap(g, luminance, p0, q, x1 - x0, exponent.data(), w.data() + x0,
                                  w2.data() + x0, d.data() + x0, d2.data() + x0);
               });
      for (int x = g.row_begin[y]; x < g.row_end[y]; ++x) {
        const float mean = d[x] / w[x];
        const float spread = 1 - w2[x] / (w[x] * w[x]);
        const std::size_t p = g.index(x, y);
        if (g.foreground[p] > 0 && spread > 1e-6f)
          variance[p] = std::max(0.0f, d2[x] / w[x] - mean * mean) / spread;
      }
    }
  });
}

void add_blur_tap(const Guide& g, const std::vector<float>& variance, float h, std::size_t p0,
                  std::ptrdiff_t offset, int n, float* __restrict sum, float* __restrict weight) {
  const float* fg = g.foreground.data() + p0;
  const float* v = variance.data() + p0;
  for (int x = 0; x < n; ++x) {
    sum[x] += h * fg[x + offset] * v[x + offset];
    weight[x] += h * fg[x + offset];
  }
}

void prepare_pass(const Guide& g, const DenoiserOptions& s, const Signal& in, PassInput& out) {
  for_row_blocks(g.height, s.threads, [&](int y0, int y1) {
    std::vector<float> sum(g.width), weight(g.width);
    for (int y = y0; y < y1; ++y) {
      const float h0 = kBinomial[1] * kBinomial[1];
      for (int x = g.row_begin[y]; x < g.row_end[y]; ++x) {
        const std::size_t p = g.index(x, y);
        out.luminance[p] = kLumaR * in.r[p] + kLumaG * in.g[p] + kLumaB * in.b[p];
        sum[x] = h0 * in.variance[p];
        weight[x] = h0;
      }
      for_taps(g, y, 1, 1,
               [&](int i, int j, int, int, int x0, int x1, std::size_t p0, std::ptrdiff_t q) {
                 add_blur_tap(g, in.variance, kBinomial[i + 1] * kBinomial[j + 1], p0, q, x1 - x0,
                              sum.data() + x0, weight.data() + x0);
               });
      for (int x = g.row_begin[y]; x < g.row_end[y]; ++x) {
        const std::size_t p = g.index(x, y);
        if (g.foreground[p] > 0)
          out.scale[p] = 1 / (s.sigma_luminance * std::sqrt(sum[x] / weight[x]) + 1e-10f);
      }
    }
  });
}

void add_atrous_tap(const Guide& g, const Signal& in, const PassInput& stop, float h,
                    std::size_t p0, std::ptrdiff_t offset, int n, const float* exponent,
                    float* __restrict r, float* __restrict gr, float* __restrict b,
                    float* __restrict w, float* __restrict v) {
  const float* fg = g.foreground.data() + p0;
  const float* l = stop.luminance.data() + p0;
  const float* scale = stop.scale.data() + p0;
  const float* cr = in.r.data() + p0;
  const float* cg = in.g.data() + p0;
  const float* cb = in.b.data() + p0;
  const float* var = in.variance.data() + p0;
  for (int x = 0; x < n; ++x) {
    const float l_term = std::abs(l[x] - l[x + offset]) * scale[x];
    const float weight = h * fg[x + offset] * exp_nonpositive(-(exponent[x] + l_term));
    r[x] += weight * cr[x + offset];
    gr[x] += weight * cg[x + offset];
    b[x] += weight * cb[x + offset];
    w[x] += weight;
    v[x] += weight * weight * var[x + offset];
  }
}

// One à-trous pass with taps `step` pixels apart: `out` gets every foreground pixel.
void atrous_pass(const Guide& g, const DenoiserOptions& s, int step, const Signal& in,
                 const PassInput& stop, Signal& out) {
  for_row_blocks(g.height, s.threads, [&](int y0, int y1) {
    std::vector<float> exponent(g.width), r(g.width), gr(g.width), b(g.width), w(g.width),
        v(g.width);
    const float h0 = kB3[2] * kB3[2];
    for (int y = y0; y < y1; ++y) {
      for (int x = g.row_begin[y]; x < g.row_end[y]; ++x) {
        const std::size_t p = g.index(x, y);
        r[x] = h0 * in.r[p];
        gr[x] = h0 * in.g[p];
        b[x] = h0 * in.b[p];
        w[x] = h0;
        v[x] = h0 * h0 * in.variance[p];
      }
      for_taps(g, y, 2, step,
               [&](int i, int j, int dx, int dy, int x0, int x1, std::size_t p0, std::ptrdiff_t q) {
                 geometric_exponents(g, s.sigma_normal, p0, q, static_cast<float>(dx),
                                     static_cast<float>(dy), x1 - x0, exponent.data());
                 add_atrous_tap(g, in, stop, kB3[i + 2] * kB3[j + 2], p0, q, x1 - x0,
                                exponent.data(), r.data() + x0, gr.data() + x0, b.data() + x0,
                                w.data() + x0, v.data() + x0);
               });
      for (int x = g.row_begin[y]; x < g.row_end[y]; ++x) {
        const std::size_t p = g.index(x, y);
        if (g.foreground[p] == 0) continue;
        out.r[p] = r[x] / w[x];
        out.g[p] = gr[x] / w[x];
        out.b[p] = b[x] / w[x];
        out.variance[p] = v[x] / (w[x] * w[x]);
      }
    }
  });
}

// Everything the filter works in, kept by each calling thread from frame to frame: at 640 x 480
// faulting in fresh pages for it costs more than the filtering itself.
struct Workspace {
  Guide guide;
  Signal signal, next;
  PassInput stop;
};

Eigen::Vector3f modulation(const FrameBuffers& frame, const DenoiserOptions& s, std::size_t i) {
  return frame.albedo[i].cwiseMax(s.albedo_floor);
}

// Step 1 into w.signal, and its luminance into w.stop, over the guide's rectangle.
void demodulate(const FrameBuffers& frame, const DenoiserOptions& s, Workspace& w) {
  const Guide& g = w.guide;
  const std::size_t n = g.pixels();
  w.signal.reset(n);
  w.next.reset(n);
  w.stop.luminance.assign(n, 0.0f);
  w.stop.scale.assign(n, 0.0f);
  for (int y = 0; y < g.height; ++y) {
    for (int x = g.row_begin[y]; x < g.row_end[y]; ++x) {
      const std::size_t i = g.index(x, y), fi = frame.index(x + g.left, y + g.top);
      if (g.foreground[i] == 0) continue;  // background colour stays 0: it may be NaN
      const Eigen::Vector3f e = frame.beauty[fi].cwiseQuotient(modulation(frame, s, fi));
      w.signal.r[i] = e.x();
      w.signal.g[i] = e.y();
      w.signal.b[i] = e.z();
      w.stop.luminance[i] = kLumaR * e.x() + kLumaG * e.y() + kLumaB * e.z();
    }
  }
}

void remodulate(const FrameBuffers& frame, const DenoiserOptions& s, const Guide& g,
                const Signal& signal, std::vector<Eigen::Vector3f>& out) {
  for (int y = 0; y < g.height; ++y) {
    for (int x = g.row_begin[y]; x < g.row_end[y]; ++x) {
      const std::size_t i = g.index(x, y), fi = frame.index(x + g.left, y + g.top);
      if (g.foreground[i] == 0) continue;
      out[fi] = Eigen::Vector3f(signal.r[i], signal.g[i], signal.b[i])
                    .cwiseProduct(modulation(frame, s, fi));
    }
  }
}

// Steps 1-4 on the foreground of `out`, which holds the beauty.
void filter(const FrameBuffers& frame, const DenoiserOptions& s, Workspace& w,
            std::vector<Eigen::Vector3f>& out) {
  fill_guide(frame, s, w.guide);
  demodulate(frame, s, w);
  estimate_variance(w.guide, s, w.stop.luminance, w.signal.variance);
  for (int k = 0; k < s.iterations; ++k) {
    prepare_pass(w.guide, s, w.signal, w.stop);
    atrous_pass(w.guide, s, 1 << k, w.signal, w.stop, w.next);
    std::swap(w.signal, w.next);
  }
  remodulate(frame, s, w.guide, w.signal, out);
}

}  // namespace

std::vector<Eigen::Vector3f> denoise(const FrameBuffers& frame, const DenoiserOptions& settings) {
  check_settings(settings);
  check_frame(frame);
  std::vector<Eigen::Vector3f> result = frame.beauty;
  if (settings.iterations == 0) return result;
  thread_local Workspace workspace;
  filter(frame, settings, workspace, result);
  return result;
}

}  // namespace lasyn
