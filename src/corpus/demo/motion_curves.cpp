#include "corpus/demo/motion_curves.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace lasyn {
namespace {

// The frames whose times fall in [from, to], clipped to the grid.
struct FrameRange {
  int first = 0, last = -1;
};

FrameRange frames_between(const FrameGrid& grid, double from, double to) {
  const double first = std::max(0.0, std::ceil(from * grid.rate));
  const double last = std::min(grid.frames - 1.0, std::floor(to * grid.rate));
  if (!(first <= last)) return {};
  return {static_cast<int>(first), static_cast<int>(last)};
}

double pole(const FrameGrid& grid, double tau) { return std::exp(-1.0 / (tau * grid.rate)); }

// From `from` to `to` across a ramp of half-width `half` centred on `boundary`.
double blend(double from, double to, double boundary, double half, double t) {
  if (half <= 0) return t < boundary ? from : to;
  return from + (to - from) * ease((t - boundary + half) / (2 * half));
}

}  // namespace

double ease(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x * x * x * (x * (6 * x - 15) + 10);
}

std::vector<double> ramped_levels(const FrameGrid& grid, const std::vector<LevelSpan>& spans,
                                  const std::vector<double>& ramps) {
  std::vector<double> curve = grid.zeros();
  if (spans.empty()) return curve;
  if (ramps.size() + 1 != spans.size()) {
    throw Error(fmt::format("ramped_levels: {} spans need {} ramps, got {}", spans.size(),
                            spans.size() - 1, ramps.size()));
  }
  std::vector<double> half(ramps.size());
  for (std::size_t k = 0; k < ramps.size(); ++k) {
    const double shorter =
        std::min(spans[k].end - spans[k].start, spans[k + 1].end - spans[k + 1].start);
    half[k] = 0.5 * std::clamp(ramps[k], 0.0, std::max(0.0, shorter));
  }
  std::size_t k = 0;
  for (int i = 0; i < grid.frames; ++i) {
    const double t = grid.time(i);
    while (k + 1 < spans.size() && t >= spans[k].end) ++k;
    double value = spans[k].level;
    if (k > 0 && t < spans[k].start + half[k - 1]) {
      value = blend(spans[k - 1].level, value, spans[k].start, half[k - 1], t);
    } else if (k + 1 < spans.size() && t >= spans[k].end - half[k]) {
      value = blend(value, spans[k + 1].level, spans[k].end, half[k], t);
    }
    curve[i] = value;
  }
  return curve;
}

void add_bump(const FrameGrid& grid, std::vector<double>& curve, double centre, double rise,
              double fall, double amplitude) {
  const FrameRange range = frames_between(grid, centre - rise, centre + fall);
  for (int i = range.first; i <= range.last; ++i) {
    const double dt = grid.time(i) - centre;
    const double width = dt < 0 ? rise : fall;
    const double phase = width > 0 ? dt / width : 0.0;
    curve[i] += amplitude * 0.5 * (1 + std::cos(std::numbers::pi * phase));
  }
}

void add_plateau(const FrameGrid& grid, std::vector<double>& curve, double start, double end,
                 double ramp, double amplitude) {
  const double half = 0.5 * std::max(0.0, ramp);
  const FrameRange range = frames_between(grid, start - half, end + half);
  for (int i = range.first; i <= range.last; ++i) {
    const double t = grid.time(i);
    const double up = blend(0, 1, start, half, t);
    const double down = blend(1, 0, end, half, t);
    curve[i] += amplitude * up * down;
  }
}

void low_pass(const FrameGrid& grid, std::vector<double>& curve, double tau) {
  if (curve.empty() || tau <= 0) return;
  const double a = pole(grid, tau);
  for (std::size_t i = 1; i < curve.size(); ++i) curve[i] = a * curve[i - 1] + (1 - a) * curve[i];
}

void low_pass_zero_phase(const FrameGrid& grid, std::vector<double>& curve, double tau) {
  low_pass(grid, curve, tau);
  std::reverse(curve.begin(), curve.end());
  low_pass(grid, curve, tau);
  std::reverse(curve.begin(), curve.end());
}

std::vector<double> random_drift(const FrameGrid& grid, double tau, double sd, Rng& rng) {
  const double a = pole(grid, tau);
  // Variance of the two-pole cascade for unit white noise: (1-a)^4 sum (n+1)^2 a^(2n).
  const double variance = std::pow(1 - a, 4) * (1 + a * a) / std::pow(1 - a * a, 3);
  const double gain = sd / std::sqrt(variance);
  // The cascade forgets its zero start like n a^n: ten time constants leave < 1e-3 of it.
  const int warm_up = static_cast<int>(std::ceil(10 * tau * grid.rate));
  std::vector<double> drift = grid.zeros();
  double first = 0, second = 0;
  for (int i = -warm_up; i < grid.frames; ++i) {
    first = a * first + (1 - a) * gain * rng.normal();
    second = a * second + (1 - a) * first;
    if (i >= 0) drift[i] = second;
  }
  return drift;
}

}  // namespace lasyn
