// SPTK 3's pitch trackers (RAPT and SWIPE') as an independent oracle of the acoustic
// generator's pitch: the demo corpus's F0 ground truth is plan.f0_at every 5 ms, so what SPTK
// hears in the synthesized laugh must agree with it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "../unit/laugh_voice_plans.hpp"
#include "core/rng.hpp"
#include "corpus/laugh_voice.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing::BoutScore;

constexpr double kRate = 16000;
constexpr int kShift = 80;  // samples: 5 ms, the corpus's F0 frame shift

// The stdout of a shell command, or nullopt when it fails.
std::optional<std::string> run(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return std::nullopt;
  std::string out;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  if (::pclose(pipe) != 0) return std::nullopt;
  return out;
}

// Debian installs SPTK's programs in a directory of their own, which `sptk path` prints.
std::string sptk_directory() {
  const std::optional<std::string> path = run("sptk path 2>/dev/null");
  if (!path || path->empty()) return "";
  return path->substr(0, path->find_last_not_of("\n") + 1);
}

class LaughVoiceSptk : public ::testing::Test {
 protected:
  void SetUp() override {
    sptk_ = sptk_directory();
    ASSERT_FALSE(sptk_.empty()) << "SPTK is missing (`sptk path` failed): run ci/install-deps";
    ASSERT_TRUE(fs::exists(fs::path(sptk_) / "pitch")) << sptk_ << "/pitch is missing";
    dir_ = fs::temp_directory_path() /
           ("laugh_voice_sptk_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // SPTK's `pitch` on `samples` at 16 kHz: F0 in Hz per 80-sample frame, 0 when unvoiced.
  // RAPT's thresholds assume 16-bit sample values, so the signal is scaled to that range.
  std::vector<float> pitch(const std::vector<float>& samples, int algorithm) {
    const fs::path in = dir_ / "in.f32", out = dir_ / "out.f32";
    {
      std::ofstream file(in, std::ios::binary);
      for (float x : samples) {
        const float scaled = x * 32768.0f;
        file.write(reinterpret_cast<const char*>(&scaled), sizeof scaled);
      }
    }
    const std::string command = "'" + sptk_ + "/pitch' -a " + std::to_string(algorithm) +
                                " -s 16 -p " + std::to_string(kShift) + " -L 80 -H 700 -o 1 '" +
                                in.string() + "' > '" + out.string() + "'";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::ifstream file(out, std::ios::binary);
    std::vector<float> f0;
    float value;
    while (file.read(reinterpret_cast<char*>(&value), sizeof value)) f0.push_back(value);
    return f0;
  }

  std::string sptk_;
  fs::path dir_;
};

struct Agreement {
  double gross_errors = 0;  // share of the frames voiced in both that are >20% off
  double voicing = 0;       // share of all frames with the same voicing decision
  int voiced_in_both = 0;
};

// Where SPTK's frame i lies, in frames of 5 ms: SWIPE' centres frame i on sample i * shift,
// RAPT (the ESPS get_f0 code inside SPTK) reports each frame one shift later, as the test
// below measures.
int frame_offset(int algorithm) {
  return algorithm == 0 ? 1 : 0;
}

// Frame i of SPTK's output against the ground truth f0_at((i + offset) * 5 ms).
Agreement compare(const LaughPlan& plan, const std::vector<float>& f0, int offset) {
  Agreement a;
  int same_voicing = 0, gross = 0;
  for (std::size_t i = 0; i < f0.size(); ++i) {
    const double truth = plan.f0_at(static_cast<double>(i + offset) * kShift / kRate);
    const bool voiced = f0[i] > 0;
    same_voicing += voiced == (truth > 0);
    if (voiced && truth > 0) {
      ++a.voiced_in_both;
      gross += std::abs(f0[i] - truth) > 0.2 * truth;
    }
  }
  a.gross_errors = a.voiced_in_both ? static_cast<double>(gross) / a.voiced_in_both : 1.0;
  a.voicing = f0.empty() ? 0.0 : static_cast<double>(same_voicing) / f0.size();
  return a;
}

// A sawtooth whose F0 glides exponentially from 100 to 400 Hz and back, 2 s each way.
double glide_f0(double t) {
  return 100 * std::pow(4.0, t < 2 ? t / 2 : (4 - t) / 2);
}

std::vector<float> gliding_sawtooth() {
  std::vector<float> x(static_cast<std::size_t>(4 * kRate));
  double phase = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    phase += glide_f0(static_cast<double>(i) / kRate) / kRate;
    phase -= std::floor(phase);
    x[i] = static_cast<float>(0.5 * (phase - 0.5));
  }
  return x;
}

// The time shift, in quarter frames from -2 to +2 frames, that best aligns SPTK's track of the
// gliding sawtooth with its true F0.
double best_alignment(const std::vector<float>& f0) {
  double best = 0, best_error = INFINITY;
  for (int quarter = -8; quarter <= 8; ++quarter) {
    double error = 0;
    for (std::size_t i = 10; i + 10 < f0.size(); ++i) {
      if (f0[i] <= 0) continue;
      const double t = (static_cast<double>(i) + quarter / 4.0) * kShift / kRate;
      error += std::pow(std::log(f0[i] / glide_f0(t)), 2);
    }
    if (error < best_error) best_error = error, best = quarter / 4.0;
  }
  return best;
}

TEST_F(LaughVoiceSptk, PitchFramesLieWhereTheComparisonAssumes) {
  const std::vector<float> x = gliding_sawtooth();
  for (int algorithm : {0, 1}) {
    const std::vector<float> f0 = pitch(x, algorithm);
    // One frame per started shift.
    ASSERT_EQ(f0.size(), x.size() / kShift) << "algorithm " << algorithm;
    EXPECT_NEAR(best_alignment(f0), frame_offset(algorithm), 0.5) << "algorithm " << algorithm;
  }
}

// Realistic laughs: bouts of 6-10 syllables at 4-6 per second, F0 decaying from about 450 to
// 250 Hz, a voiceless syllable, a nasal one, inhalations.
std::vector<LaughPlan> laughs() {
  return {
      testing::laugh_voice_plan("laugh_a", {{8, 5.0, Phone::A, 450, 250, 5, -1, 0.4}}),
      testing::laugh_voice_plan("laugh_ax_e", {{10, 6.0, Phone::Ax, 470, 260, 7, 3, 0.3},
                                               {6, 4.0, Phone::E, 400, 240, 4, -1, 0.5}}),
      testing::laugh_voice_plan("laugh_o_i", {{7, 4.5, Phone::O, 430, 250, 2, -1, 0.25},
                                              {9, 5.5, Phone::I, 440, 260, 6, 1, 0.6}}),
  };
}

TEST_F(LaughVoiceSptk, RaptAndSwipeHearThePlannedPitch) {
  Rng rng(2024);
  for (const LaughPlan& plan : laughs()) {
    const std::vector<float> audio = synthesize_laugh_voice(plan, kRate, rng);
    for (int algorithm : {0, 1}) {
      const char* name = algorithm == 0 ? "RAPT" : "SWIPE'";
      const std::vector<float> f0 = pitch(audio, algorithm);
      ASSERT_EQ(f0.size(), (audio.size() + kShift - 1) / kShift) << name;
      const Agreement a = compare(plan, f0, frame_offset(algorithm));
      std::printf(
          "%s %-7s: gross pitch errors %.2f%% of %d frames voiced in both, voicing "
          "agreement %.1f%% of %zu frames\n",
          plan.name.c_str(), name, 100 * a.gross_errors, a.voiced_in_both, 100 * a.voicing,
          f0.size());
      EXPECT_GT(a.voiced_in_both, 100) << plan.name << " " << name;
      EXPECT_LT(a.gross_errors, 0.05) << plan.name << " " << name;
      EXPECT_GT(a.voicing, 0.90) << plan.name << " " << name;
    }
  }
}

}  // namespace
}  // namespace lasyn
