#include "corpus/demo/phone_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lasyn {
namespace {

// 0 before x = 0, 1 after x = 1, a half cosine between: smooth in value and slope.
double ramp(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * x);
}

// Attack over `attack` seconds, an exponential glide from 1 to `final_gain`, release over
// `release` seconds.
double contour(double t, double duration, double attack, double final_gain, double release) {
  if (t < 0 || t > duration) return 0;
  const double glide = std::pow(final_gain, t / duration);
  return ramp(t / attack) * glide * ramp((duration - t) / release);
}

}  // namespace

double nucleus_envelope(double t, double duration) {
  return contour(t, duration, std::min(0.008, duration / 4), 0.55, std::min(0.02, duration / 3));
}

double onset_envelope(double t, double duration) {
  if (t < 0 || t > duration) return 0;
  // The breath grows from 30% to full strength, reached as the vowel begins.
  return ramp(t / std::min(0.01, duration / 3)) * std::pow(0.3, 1 - t / duration);
}

double onset_tail(double t) {
  if (t < 0 || t > kOnsetTailSeconds) return 0;
  return ramp(1 - t / kOnsetTailSeconds);
}

double voiceless_envelope(double t, double duration) {
  return contour(t, duration, std::min(0.015, duration / 4), 0.4, std::min(0.04, duration / 3));
}

}  // namespace lasyn
