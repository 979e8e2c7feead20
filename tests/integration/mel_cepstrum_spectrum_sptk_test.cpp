// MelCepstrumAnalyzer::analyse_power_spectrum against SPTK 3.9's `mcep -q 4` (periodogram
// input) on pitch-adaptive envelopes of speech that is not ours: espeak-ng sentences, a male
// voice and a high female one, resampled by sox to 16 and 48 kHz, F0 by our F0Estimator and
// envelopes by SpectralEnvelopeAnalyzer (N / 2 + 1 bins per 5 or 10 ms frame). The envelopes are
// written as float32, mcep reads them with the same -a -m -l -e and iteration flags as ours,
// and ours analyses the very float-rounded values mcep read: every coefficient of every frame
// must be within 1e-3 of mcep's. Also printed: Newton steps and speed of the full UELS
// iteration, and how far the -j 0 start (the HTS STRAIGHT recipe's) lies from its result.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "synth/f0_estimator.hpp"
#include "synth/mel_cepstrum.hpp"
#include "synth/spectral_envelope.hpp"
#include "tests/support/command.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;

using testing_support::read_float32_as_double;
using testing_support::run_checked;
using testing_support::ScratchDir;

namespace fs = std::filesystem;

struct Recipe {
  std::string name;
  int rate;
  double frame_period;  // s; 10 ms where 5 ms frames would only make the test slower
  double alpha;
  int min_iterations = 2, max_iterations = 30;  // mcep -i, -j
  double threshold = 0.001;                     // mcep -d

  std::string mcep_flags() const {
    return fmt::format("-a {} -m 34 -e 1.0E-08 -i {} -j {} -d {}", alpha, min_iterations,
                       max_iterations, threshold);
  }
};

struct Utterance {
  std::string name, voice, text;
};

const std::vector<Utterance> kUtterances = {
    {"male", "-v en", "The quick brown fox jumps over the lazy dog."},
    {"female", "-v en+f3 -p 99", "Oh really? Ha ha ha, that is wonderful!"},
};

// 16 kHz with mcep's default iteration flags and with stricter ones, 48 kHz with the defaults.
const std::vector<Recipe> kRecipes = {
    {"16k", 16000, 0.005, 0.42},
    {"16k_strict", 16000, 0.01, 0.42, 3, 50, 1e-5},
    {"48k", 48000, 0.01, 0.55},
};

class MelCepstrumSpectrumAgainstSptk : public ::testing::Test {
 protected:
  void SetUp() override {
    if (oracle_missing(missing_programs({"sptk", "espeak-ng", "sox"}))) return;
  }
};

std::vector<float> read_pcm(const fs::path& path) {
  const std::string bytes = read_file(path);
  std::vector<std::int16_t> values(bytes.size() / sizeof(std::int16_t));
  std::memcpy(values.data(), bytes.data(), values.size() * sizeof(std::int16_t));
  std::vector<float> samples(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) samples[i] = values[i] / 32768.0f;
  return samples;
}

struct Comparison {
  std::size_t frames = 0, voiced = 0, iterations = 0, not_converged = 0;
  double max_difference = 0;  // ours vs mcep -q 4, any coefficient
  double start_distance = 0;  // mean distortion of the -j 0 start from the full fit, dB
  double start_c0 = 0;        // mean c~(0) of the start minus the full fit's
  double envelope_seconds = 0, mcep_seconds = 0;
};

void accumulate(Comparison& total, const Comparison& c) {
  total.frames += c.frames;
  total.voiced += c.voiced;
  total.iterations += c.iterations;
  total.not_converged += c.not_converged;
  total.max_difference = std::max(total.max_difference, c.max_difference);
  total.start_distance += c.start_distance;
  total.start_c0 += c.start_c0;
  total.envelope_seconds += c.envelope_seconds;
  total.mcep_seconds += c.mcep_seconds;
}

// Processor time, not wall-clock time: the figures stay meaningful on a loaded machine.
double seconds_since(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

Comparison compare(const Recipe& recipe, const Utterance& u, const ScratchDir& dir) {
  const std::string base = (dir / (u.name + "_" + std::to_string(recipe.rate))).string();
  if (!fs::exists(base + ".raw")) {
    run_checked("espeak-ng " + u.voice + " -w '" + base + ".wav' '" + u.text + "'");
    run_checked("sox -D '" + base + ".wav' -r " + std::to_string(recipe.rate) +
                " -b 16 -e signed-integer -c 1 -t raw '" + base + ".raw'");
  }
  const std::vector<float> samples = read_pcm(base + ".raw");
  const std::vector<double> signal(samples.begin(), samples.end());
  const std::vector<double> f0 =
      F0Estimator(recipe.rate, {.frame_period = recipe.frame_period}).Run(samples);
  const auto period = static_cast<std::size_t>(std::lround(recipe.rate * recipe.frame_period));

  Comparison c;
  std::clock_t start = std::clock();
  const auto envelopes =
      spectral_envelopes(signal, f0, period, {.sample_rate = 1.0 * recipe.rate}, 1);
  c.envelope_seconds = seconds_since(start);
  c.frames = envelopes.size();
  for (double v : f0) c.voiced += v > 0;
  const std::size_t bins = envelopes.front().size(), n = 2 * (bins - 1);

  std::string bytes;
  for (const auto& envelope : envelopes)
    for (double v : envelope) {
      const auto x = static_cast<float>(v);
      bytes.append(reinterpret_cast<const char*>(&x), sizeof x);
    }
  write_file(base + ".env", bytes);
  run_checked("sptk mcep -q 4 -l " + std::to_string(n) + " " + recipe.mcep_flags() + " '" + base +
              ".env' > '" + base + ".mcep'");
  const std::vector<double> read_back = read_float32_as_double(base + ".env");
  const std::vector<double> theirs = read_float32_as_double(base + ".mcep");
  EXPECT_EQ(theirs.size(), c.frames * 35);
  if (theirs.size() != c.frames * 35) return c;

  MelCepstrumOptions options;
  options.alpha = recipe.alpha;
  options.fft_length = static_cast<int>(n);
  options.min_iterations = recipe.min_iterations;
  options.max_iterations = recipe.max_iterations;
  options.threshold = recipe.threshold;
  MelCepstrumAnalyzer analyzer(options);
  options.max_iterations = 0;
  MelCepstrumAnalyzer start_only(options);
  std::vector<MelCepstrumResult> ours(c.frames);
  start = std::clock();
  for (std::size_t f = 0; f < c.frames; ++f)
    ours[f] = analyzer.analyse_power_spectrum(std::span(read_back).subspan(f * bins, bins));
  c.mcep_seconds = seconds_since(start);

  for (std::size_t f = 0; f < c.frames; ++f) {
    c.iterations += static_cast<std::size_t>(ours[f].iterations);
    c.not_converged += !ours[f].converged;
    for (std::size_t m = 0; m < 35; ++m) {
      const double difference = std::abs(ours[f].coefficients[m] - theirs[f * 35 + m]);
      EXPECT_LT(difference, 1e-3) << recipe.name << " " << u.name << " frame " << f << " m " << m;
      c.max_difference = std::max(c.max_difference, difference);
    }
    const std::vector<double> initial =
        start_only.analyse_power_spectrum(std::span(read_back).subspan(f * bins, bins))
            .coefficients;
    double sum = 0;
    for (std::size_t m = 1; m < 35; ++m) sum += std::pow(initial[m] - ours[f].coefficients[m], 2);
    c.start_distance +=
        10 / std::numbers::ln10 * std::sqrt(2 * sum) / static_cast<double>(c.frames);
    c.start_c0 += (initial[0] - ours[f].coefficients[0]) / static_cast<double>(c.frames);
  }
  return c;
}

TEST_F(MelCepstrumSpectrumAgainstSptk, EqualsMcepQ4OnSpeechEnvelopes) {
  const ScratchDir dir("mcep_spectrum_sptk");
  for (const Recipe& recipe : kRecipes) {
    Comparison total;
    for (const Utterance& u : kUtterances) {
      const Comparison c = compare(recipe, u, dir);
      ASSERT_GT(c.frames, 100u) << recipe.name << " " << u.name;
      EXPECT_GT(c.voiced, c.frames / 4) << recipe.name << " " << u.name;
      accumulate(total, c);
    }
    const auto frames = static_cast<double>(total.frames);
    std::cout << recipe.name << " (" << recipe.mcep_flags() << "): " << total.frames << " frames ("
              << total.voiced << " voiced), largest |ours - mcep -q 4| " << total.max_difference
              << ", " << static_cast<double>(total.iterations) / frames
              << " Newton steps per frame, " << total.not_converged << " not converged; envelopes "
              << frames / total.envelope_seconds << " frames/s, mel-cepstra "
              << frames / total.mcep_seconds
              << " frames/s; -j 0 start from the fit: " << total.start_distance / kUtterances.size()
              << " dB distortion, c0 " << total.start_c0 / kUtterances.size() << "\n";
    EXPECT_LT(total.max_difference, 1e-3) << recipe.name;
  }
}

}  // namespace
}  // namespace lasyn
