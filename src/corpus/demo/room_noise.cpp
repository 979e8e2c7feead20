#include "corpus/demo/room_noise.hpp"

#include <cmath>
#include <numbers>

namespace lasyn {
namespace {

constexpr double kNoiseCorner = 800;  // Hz; room noise is mostly low-frequency rumble
constexpr double kHumHz = 50;
constexpr double kHumBelowNoiseDb = 10;  // the hum is audible only on close listening

double power_of_db(double db) { return std::pow(10.0, db / 10); }

}  // namespace

RoomNoise::RoomNoise(double sample_rate, Rng& rng)
    : pole_(std::exp(-2 * std::numbers::pi * kNoiseCorner / sample_rate)) {
  // Split the total power between noise and hum, then undo the low-pass's power gain on white
  // noise, (1 - p) / (1 + p), so that the level is the same at every sample rate.
  const double total = power_of_db(kLevelDbfs);
  const double hum_share = 1 / (1 + power_of_db(kHumBelowNoiseDb));
  const double hum_amplitude = std::sqrt(2 * total * hum_share);
  // Uniform noise of this spread has unit variance; low-passed, it is as Gaussian as any.
  noise_scale_ = std::sqrt(3 * total * (1 - hum_share) * (1 + pole_) / (1 - pole_));
  const double w = 2 * std::numbers::pi * kHumHz / sample_rate;
  const double phase = 2 * std::numbers::pi * rng.uniform();
  hum_coefficient_ = 2 * std::cos(w);
  hum_[0] = hum_amplitude * std::sin(phase - w);
  hum_[1] = hum_amplitude * std::sin(phase - 2 * w);
}

double RoomNoise::next(Rng& rng) {
  state_ = (1 - pole_) * noise_scale_ * rng.uniform(-1, 1) + pole_ * state_;
  const double hum = hum_coefficient_ * hum_[0] - hum_[1];
  hum_[1] = hum_[0];
  hum_[0] = hum;
  return state_ + hum;
}

}  // namespace lasyn
