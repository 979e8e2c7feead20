// mel_cepstrum() against SPTK 3.9's `mcep` on speech that is not ours (espeak-ng sentences,
// resampled by sox), through the HTS demo's recipe
//   x2x +sf | frame -l 400 -p 80 | window -l 400 -L 512 -w 1 -n 1 |
//   mcep -a 0.42 -m 34 -l 512 -e 1.0E-08
// at 16 kHz, the same with SPTK's default Blackman window, and the 48 kHz recipe (1200-sample
// frames every 240, 2048-point FFT, alpha 0.55). Each of our frames is analysed from the very
// float-rounded windowed frames mcep read, and every coefficient of every frame must be within
// 1e-3 of mcep's (issue 5's bar). Our own framing and windowing must reproduce SPTK's windowed
// frames to float rounding.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "synth/mel_cepstrum.hpp"
#include "tests/support/command.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::ScratchDir;

using testing_support::read_float32_as_double;
using testing_support::run_checked;

namespace fs = std::filesystem;

struct Recipe {
  std::string name;
  int rate;
  int frame_length, frame_period, fft_length;
  SptkWindow window;
  double alpha;
};

const std::vector<Recipe> kRecipes = {
    {"hts16k", 16000, 400, 80, 512, SptkWindow::Hamming, 0.42},
    {"blackman16k", 16000, 400, 80, 512, SptkWindow::Blackman, 0.42},
    {"hts48k", 48000, 1200, 240, 2048, SptkWindow::Hamming, 0.55},
};

struct Utterance {
  std::string name, voice, text;
};

const std::vector<Utterance> kUtterances = {
    {"male", "-v en", "The quick brown fox jumps over the lazy dog, and then it laughs out loud."},
    {"female", "-v en+f3 -p 99",
     "Oh really? That is wonderful news! Ha ha, I can hardly believe it."},
};

std::vector<double> read_shorts(const fs::path& path) {
  const std::string bytes = read_file(path);
  std::vector<std::int16_t> values(bytes.size() / sizeof(std::int16_t));
  std::memcpy(values.data(), bytes.data(), values.size() * sizeof(std::int16_t));
  return {values.begin(), values.end()};
}

class MelCepstrumAgainstSptk : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scratch_ = std::make_unique<ScratchDir>("mcep_sptk"); }
  static void TearDownTestSuite() { scratch_.reset(); }

  void SetUp() override {
    if (oracle_missing(missing_programs({"sptk", "espeak-ng", "sox"}))) return;
  }

  static const fs::path& dir() { return scratch_->path(); }
  static inline std::unique_ptr<ScratchDir> scratch_;
};

struct Comparison {
  std::size_t frames = 0;
  double max_difference = 0;      // ours on SPTK's windowed frames vs mcep
  double max_own_difference = 0;  // ours on our own (double) windowed frames vs mcep
  double max_window_error = 0;    // our windowed frames vs SPTK's, relative to the frame peak
  std::size_t not_converged = 0;
  std::size_t iterations = 0;  // Newton-Raphson steps, summed over frames
  double seconds = 0;          // our analysis of SPTK's frames
};

Comparison compare(const Recipe& recipe, const Utterance& u, const fs::path& dir) {
  const std::string base = (dir / (u.name + "_" + recipe.name)).string();
  run_checked("espeak-ng " + u.voice + " -w '" + base + ".wav' '" + u.text + "'");
  // -D: no dither, so every figure below is reproducible.
  run_checked("sox -D '" + base + ".wav' -r " + std::to_string(recipe.rate) +
              " -b 16 -e signed-integer -c 1 -t raw '" + base + ".raw'");
  const std::string l = std::to_string(recipe.frame_length);
  const std::string n = std::to_string(recipe.fft_length);
  run_checked("sptk x2x +sf '" + base + ".raw' | sptk frame -l " + l + " -p " +
              std::to_string(recipe.frame_period) + " | sptk window -l " + l + " -L " + n + " -w " +
              std::to_string(static_cast<int>(recipe.window)) + " -n 1 > '" + base + ".win'");
  run_checked("sptk mcep -a " + std::to_string(recipe.alpha) + " -m 34 -l " + n + " -e 1.0E-08 '" +
              base + ".win' > '" + base + ".mcep'");
  const std::vector<double> samples = read_shorts(base + ".raw");
  const std::vector<double> windowed = read_float32_as_double(base + ".win");
  const std::vector<double> theirs = read_float32_as_double(base + ".mcep");
  const auto fft = static_cast<std::size_t>(recipe.fft_length);

  Comparison c;
  c.frames = windowed.size() / fft;
  EXPECT_EQ(windowed.size(), c.frames * fft);
  EXPECT_EQ(theirs.size(), c.frames * 35);
  const auto frames = sptk_frames(samples, static_cast<std::size_t>(recipe.frame_length),
                                  static_cast<std::size_t>(recipe.frame_period));
  EXPECT_EQ(frames.size(), c.frames);
  if (frames.size() != c.frames || theirs.size() != c.frames * 35) return c;
  const std::vector<double> window =
      sptk_window(static_cast<std::size_t>(recipe.frame_length), recipe.window);

  MelCepstrumOptions options;
  options.alpha = recipe.alpha;
  options.fft_length = recipe.fft_length;
  MelCepstrumAnalyzer analyzer(options);
  std::vector<MelCepstrumResult> ours(c.frames);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t f = 0; f < c.frames; ++f)
    ours[f] = analyzer.analyse(std::span(windowed).subspan(f * fft, fft));
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  for (std::size_t f = 0; f < c.frames; ++f) {
    std::vector<double> own(frames[f].size());
    double peak = 0, error = 0;
    for (std::size_t i = 0; i < own.size(); ++i) {
      own[i] = frames[f][i] * window[i];
      peak = std::max(peak, std::abs(own[i]));
      error = std::max(error, std::abs(own[i] - windowed[f * fft + i]));
    }
    for (std::size_t i = own.size(); i < fft; ++i)
      error = std::max(error, std::abs(windowed[f * fft + i]));
    c.max_window_error = std::max(c.max_window_error, peak > 0 ? error / peak : error);
    const std::vector<double> from_own = analyzer.analyse(own).coefficients;
    c.not_converged += !ours[f].converged;
    c.iterations += static_cast<std::size_t>(ours[f].iterations);
    for (std::size_t m = 0; m < 35; ++m) {
      const double reference = theirs[f * 35 + m];
      const double difference = std::abs(ours[f].coefficients[m] - reference);
      EXPECT_LT(difference, 1e-3) << recipe.name << " " << u.name << " frame " << f << " m " << m;
      c.max_difference = std::max(c.max_difference, difference);
      c.max_own_difference = std::max(c.max_own_difference, std::abs(from_own[m] - reference));
    }
  }
  return c;
}

TEST_F(MelCepstrumAgainstSptk, EqualsMcepOnEveryFrame) {
  for (const Recipe& recipe : kRecipes) {
    Comparison total;
    for (const Utterance& u : kUtterances) {
      const Comparison c = compare(recipe, u, dir());
      ASSERT_GT(c.frames, 200u) << recipe.name << " " << u.name;
      EXPECT_LT(c.max_window_error, 1e-6) << recipe.name << " " << u.name;
      EXPECT_LT(c.max_own_difference, 1e-3) << recipe.name << " " << u.name;
      total.frames += c.frames;
      total.max_difference = std::max(total.max_difference, c.max_difference);
      total.max_own_difference = std::max(total.max_own_difference, c.max_own_difference);
      total.max_window_error = std::max(total.max_window_error, c.max_window_error);
      total.not_converged += c.not_converged;
      total.iterations += c.iterations;
      total.seconds += c.seconds;
    }
    std::cout << recipe.name << ": " << total.frames << " frames, largest |ours - mcep| "
              << total.max_difference
              << " (from our own framing and window: " << total.max_own_difference
              << "), windowed frames within " << total.max_window_error << " of SPTK's (relative), "
              << total.not_converged << " frames stopped at 30 iterations, "
              << static_cast<double>(total.iterations) / static_cast<double>(total.frames)
              << " Newton steps per frame; " << total.frames / total.seconds
              << " frames/s (order 34, " << recipe.fft_length << "-point FFT)\n";
  }
}

}  // namespace
}  // namespace lasyn
