#include "corpus/demo/inhalation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "corpus/demo/resonator.hpp"
#include "corpus/demo/resonator_equalizer.hpp"

namespace lasyn {
namespace {

constexpr double kWhoopChance = 0.15;
// The whoop's power relative to the breath noise: a faint whistle, a few dB above the noise
// within its own critical band, far too weak for pitch trackers to call the breath voiced.
constexpr double kWhoopBelowNoiseDb = 8;
// Ingressive turbulence has little energy below about half a kilohertz.
constexpr double kHighPassHz = 500;
constexpr double kBlockSeconds = 0.001;
// The spectral peaks pick a new target this often and glide to it with this time constant.
constexpr double kWanderSeconds = 0.08;
constexpr double kGlideSeconds = 0.03;

struct Peak {
  Resonance typical;
  double spread;  // relative range of the wander of its centre
};
constexpr std::array<Peak, 2> kPeaks{{{{1300, 700}, 0.2}, {{3200, 1200}, 0.15}}};

double ramp(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * x);
}

// A slow swell over the first third and a slower fade over the last 40%.
double inhalation_envelope(double t, double duration) {
  return ramp(t / (0.35 * duration)) * ramp((duration - t) / (0.4 * duration));
}

double rms(const std::vector<double>& x) {
  double sum = 0;
  for (double v : x) sum += v * v;
  return x.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(x.size()));
}

void scale_to_rms(std::vector<double>& x, double target) {
  const double current = rms(x);
  if (current == 0) return;
  for (double& v : x) v *= target / current;
}

// White noise, high-passed, through two resonators whose centres wander.
std::vector<double> breath_noise(std::size_t samples, double sample_rate, Rng& rng) {
  const auto block =
      static_cast<std::size_t>(std::max(1.0, std::round(kBlockSeconds * sample_rate)));
  const auto wander_blocks = static_cast<std::size_t>(kWanderSeconds / kBlockSeconds);
  const double glide = 1 - std::exp(-kBlockSeconds / kGlideSeconds);
  const double high_pass = std::exp(-2 * std::numbers::pi * kHighPassHz / sample_rate);

  std::array<double, kPeaks.size()> centre{}, target{};
  for (std::size_t k = 0; k < kPeaks.size(); ++k) centre[k] = kPeaks[k].typical.frequency;
  std::array<Resonator, kPeaks.size()> resonators;
  std::vector<double> out(samples);
  double previous_input = 0, high_passed = 0;
  for (std::size_t start = 0, b = 0; start < samples; start += block, ++b) {
    for (std::size_t k = 0; k < kPeaks.size(); ++k) {
      if (b % wander_blocks == 0) {
        target[k] = kPeaks[k].typical.frequency * (1 + kPeaks[k].spread * rng.uniform(-1, 1));
      }
      centre[k] += glide * (target[k] - centre[k]);
      resonators[k].tune(centre[k], kPeaks[k].typical.bandwidth, sample_rate);
    }
    for (std::size_t i = start; i < std::min(samples, start + block); ++i) {
      const double input = rng.normal();
      high_passed = high_pass * (high_passed + input - previous_input);
      previous_input = input;
      double y = high_passed;
      for (Resonator& r : resonators) y = r.process(y);
      out[i] = y;
    }
  }
  const std::array<Resonance, kPeaks.size()> typical{kPeaks[0].typical, kPeaks[1].typical};
  equalize_resonators(out, typical, sample_rate);
  return out;
}

// A whistle gliding around 1 kHz with a slight vibrato.
std::vector<double> whoop(std::size_t samples, double sample_rate, Rng& rng) {
  const double start_hz = rng.uniform(900, 1300);
  const double end_hz = start_hz * rng.uniform(0.85, 1.1);
  const double duration = static_cast<double>(samples) / sample_rate;
  std::vector<double> out(samples);
  double phase = 0;
  for (std::size_t i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / sample_rate;
    const double vibrato = 1 + 0.02 * std::sin(2 * std::numbers::pi * 5 * t);
    const double hz = (start_hz + (end_hz - start_hz) * t / duration) * vibrato;
    phase += 2 * std::numbers::pi * hz / sample_rate;
    out[i] = std::sin(phase) + 0.2 * std::sin(2 * phase);
  }
  return out;
}

}  // namespace

std::vector<double> synthesize_inhalation(std::size_t samples, double level, double sample_rate,
                                          Rng& rng) {
  std::vector<double> out = breath_noise(samples, sample_rate, rng);
  scale_to_rms(out, 1);
  if (rng.chance(kWhoopChance)) {
    std::vector<double> w = whoop(samples, sample_rate, rng);
    scale_to_rms(w, std::pow(10.0, -kWhoopBelowNoiseDb / 20));
    for (std::size_t i = 0; i < samples; ++i) out[i] += w[i];
  }
  const double duration = static_cast<double>(samples) / sample_rate;
  for (std::size_t i = 0; i < samples; ++i) {
    out[i] *= inhalation_envelope(static_cast<double>(i) / sample_rate, duration);
  }
  scale_to_rms(out, level * kInhalationRms);
  return out;
}

}  // namespace lasyn
