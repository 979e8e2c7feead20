#pragma once

#include <cmath>
#include <vector>

#include "core/rng.hpp"

namespace lasyn {

// The building blocks of the control curves that drive the demo corpus's facial and head motion:
// one value per motion frame, frame i sampled at time i / rate. Everything here is at least
// continuous with a continuous slope, because real faces and heads have mass and a curve with a
// corner would show up as a jerk in the motion capture.
struct FrameGrid {
  int frames = 0;
  double rate = 100.0;  // frames per second

  // The whole frames of a motion lasting `duration` seconds.
  static FrameGrid of(double duration, double rate = 100.0) {
    return {static_cast<int>(std::lround(duration * rate)), rate};
  }

  double time(int frame) const { return frame / rate; }
  std::vector<double> zeros() const { return std::vector<double>(frames, 0.0); }
};

// 0 below 0, 1 above 1, 6x^5 - 15x^4 + 10x^3 in between: a ramp whose slope and curvature start
// and end at zero, and which does most of its travel in its middle third, so that a transition
// stays recognisably centred on its boundary.
double ease(double x);

// A held level over each of a run of contiguous segments.
struct LevelSpan {
  double start = 0, end = 0;  // seconds
  double level = 0;
};

// `spans` as a curve that holds each span's level and passes from one level to the next by an
// eased ramp centred on their common boundary; ramps[k] is the duration of the ramp between
// spans k and k+1. A ramp is shortened to the shorter of its two spans so that the two ramps of
// a span never overlap and every span reaches its own level. Frames outside the spans hold the
// level of the nearest one.
std::vector<double> ramped_levels(const FrameGrid& grid, const std::vector<LevelSpan>& spans,
                                  const std::vector<double>& ramps);

// Adds `amplitude` times a raised-cosine bump peaking at `centre`, rising over `rise` seconds
// before it and falling over `fall` seconds after it.
void add_bump(const FrameGrid& grid, std::vector<double>& curve, double centre, double rise,
              double fall, double amplitude);

// Adds `amplitude` over [start, end], entered and left by eased ramps of `ramp` seconds
// centred on start and end.
void add_plateau(const FrameGrid& grid, std::vector<double>& curve, double start, double end,
                 double ramp, double amplitude);

// One-pole low-pass filter with time constant `tau` seconds, started from the first value, so
// that a response lags its cause as a physical system's does.
void low_pass(const FrameGrid& grid, std::vector<double>& curve, double tau);

// The same filter run forwards then backwards: smooths without moving features in time.
void low_pass_zero_phase(const FrameGrid& grid, std::vector<double>& curve, double tau);

// A random slow wander with zero mean and stationary standard deviation `sd`: white noise through
// two cascaded one-pole low-pass filters of time constant `tau`, run in long enough beforehand
// that the first frame is already a draw from the stationary process.
std::vector<double> random_drift(const FrameGrid& grid, double tau, double sd, Rng& rng);

}  // namespace lasyn
