// The pulse/noise excitation against SPTK 3.9's `excite -p P`, which reads pitch periods in
// samples (float32, 0 = unvoiced) and writes float32 samples. Voiced input must give excite's
// samples exactly (1e-6, its float output rounding): periods held, gliding and jumping between
// frames, with two frame periods. Excite writes nothing for the last frame, so it gets the last
// period once more to cover it. With unvoiced frames between voiced stretches only the frames
// excite itself treats as voiced (F0 there and in the next frame) are compared; the last
// voiced frame before silence, noise in excite, here keeps pulses one period apart; and the
// unvoiced noise, lasyn's own, is checked for zero mean and unit variance.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "synth/pulse_noise_excitation.hpp"
#include "tests/support/command.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/sptk_period.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::shell_quoted;

using testing_support::exact_period;
using testing_support::read_float32_as_double;
using testing_support::run_checked;
using testing_support::ScratchDir;

namespace fs = std::filesystem;

constexpr double kRate = 16000;

std::vector<double> excite(const std::vector<float>& periods, int frame_period,
                           const ScratchDir& dir) {
  testing_support::write_float32(dir / "pitch.f", periods);
  run_checked("sptk excite -p " + std::to_string(frame_period) + " " +
              shell_quoted((dir / "pitch.f").string()) + " > " +
              shell_quoted((dir / "excite.f").string()));
  return read_float32_as_double(dir / "excite.f");
}

std::vector<double> to_f0(const std::vector<float>& periods) {
  std::vector<double> f0;
  for (float p : periods) f0.push_back(p > 0 ? kRate / p : 0.0);
  return f0;
}

class PulseNoiseAgainstExcite : public ::testing::Test {
 protected:
  void SetUp() override {
    if (oracle_missing(missing_programs({"sptk"}))) return;
  }
  ScratchDir dir_{"pulse_noise_excite"};
};

// Held at 64, gliding to 100.5, jumping to 57.25, gliding to 161.3 with uneven steps, jumping
// back and forth.
std::vector<float> voiced_periods() {
  std::vector<float> periods;
  for (int t = 0; t < 8; ++t) periods.push_back(64);
  for (int t = 1; t <= 20; ++t) periods.push_back(64 + 36.5f * t / 20);
  periods.push_back(57.25f);
  for (int t = 1; t <= 25; ++t) periods.push_back(57.25f + 104.05f * std::pow(t / 25.0f, 1.5f));
  for (float p : {90.0f, 141.7f, 33.3f, 33.3f, 250.9f, 120.0f}) periods.push_back(p);
  for (float& p : periods) p = exact_period(kRate, p);
  return periods;
}

TEST_F(PulseNoiseAgainstExcite, VoicedOnlyEqualsExcite) {
  for (int frame_period : {80, 37}) {
    std::vector<float> periods = voiced_periods();
    const std::vector<double> ours =
        pulse_noise_excitation(to_f0(periods), {kRate, frame_period, 1});
    periods.push_back(periods.back());
    const std::vector<double> theirs = excite(periods, frame_period, dir_);
    ASSERT_EQ(ours.size(), theirs.size());
    int pulses = 0;
    for (std::size_t n = 0; n < ours.size(); ++n) {
      ASSERT_NEAR(ours[n], theirs[n], 1e-6) << "sample " << n << ", P " << frame_period;
      pulses += theirs[n] != 0;
    }
    EXPECT_GT(pulses, static_cast<int>(ours.size() / 251)) << frame_period;  // 251: longest period
  }
}

TEST_F(PulseNoiseAgainstExcite, VoicedStretchesAroundUnvoicedMatchExcite) {
  constexpr int kFrame = 80;
  std::vector<float> periods;
  for (int t = 0; t < 30; ++t) periods.push_back(exact_period(kRate, 40 + 0.9f * t));
  for (int t = 0; t < 100; ++t) periods.push_back(0);
  for (int t = 0; t < 30; ++t)
    periods.push_back(exact_period(kRate, t < 10 ? 128 : 128 - 2.9f * t));
  const std::vector<double> ours = pulse_noise_excitation(to_f0(periods), {kRate, kFrame, 8});
  periods.push_back(periods.back());
  const std::vector<double> theirs = excite(periods, kFrame, dir_);
  ASSERT_EQ(ours.size(), theirs.size());

  std::size_t compared = 0;
  for (std::size_t t = 0; t + 1 < periods.size(); ++t) {
    if (periods[t] == 0 || periods[t + 1] == 0) continue;
    for (std::size_t n = t * kFrame; n < (t + 1) * kFrame; ++n) {
      ASSERT_NEAR(ours[n], theirs[n], 1e-6) << "sample " << n;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 59u * kFrame);

  // Frame 29 (period 66.1): excite's M-sequence (+-1); ours continues the pulse train at frame
  // 29's period.
  const double last_period = periods[29];
  std::size_t previous = 0;
  for (std::size_t n = 28 * kFrame; n < 29 * kFrame; ++n) {
    if (ours[n] != 0) previous = n;
  }
  ASSERT_GT(previous, 0u);
  int pulses = 0;
  for (std::size_t n = 29 * kFrame; n < 30 * kFrame; ++n) {
    EXPECT_EQ(std::abs(theirs[n]), 1.0) << n;
    if (ours[n] == 0) continue;
    EXPECT_NEAR(ours[n], std::sqrt(last_period), 1e-12);
    EXPECT_NEAR(static_cast<double>(n - previous), last_period, 1.0) << n;
    previous = n;
    ++pulses;
  }
  EXPECT_GE(pulses, 1);

  double sum = 0, squares = 0;
  for (std::size_t n = 30 * kFrame; n < 130 * kFrame; ++n) {
    sum += ours[n];
    squares += ours[n] * ours[n];
  }
  const double count = 100.0 * kFrame, mean = sum / count;
  EXPECT_NEAR(mean, 0.0, 0.05);                           // sd of the estimate 0.011
  EXPECT_NEAR(squares / count - mean * mean, 1.0, 0.07);  // sd 0.016
}

}  // namespace
}  // namespace lasyn
