// The MLSA filter against SPTK 3.9's `mlsadf`, the reference the issue names: the same
// mel-cepstra and excitation (float-rounded, since SPTK reads and writes floats) through
// `mlsadf -m M -a A -p 80 [-i I] -P L [-k] [-v]` and through mlsa_synthesis /
// mlsa_inverse_filtering must agree to 1e-4 relative RMS. The mel-cepstra are random but
// smooth over frames and of speech-like size; the excitations are SPTK's own: `excite` (pulses
// of height sqrt(period) with noise in unvoiced frames) on a gliding pitch track, and `nrand`
// white noise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "synth/mlsa_filter.hpp"
#include "tests/support/command.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/relative_rms.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::ScratchDir;

using testing_support::read_float32_as_double;
using testing_support::relative_rms;
using testing_support::run_checked;

namespace fs = std::filesystem;

constexpr int kFramePeriod = 80;
constexpr int kFrames = 200;

// Writes the values as float and rounds them in place to what SPTK will read.
void write_floats(const fs::path& path, std::vector<double>& values) {
  const std::vector<float> rounded(values.begin(), values.end());
  testing_support::write_float32(path, rounded);
  values.assign(rounded.begin(), rounded.end());
}

void write_frames(const fs::path& path, std::vector<std::vector<double>>& frames) {
  std::vector<double> flat;
  for (const auto& frame : frames) flat.insert(flat.end(), frame.begin(), frame.end());
  write_floats(path, flat);
  std::size_t i = 0;
  for (auto& frame : frames) {
    for (double& v : frame) v = flat[i++];
  }
}

// Speech-like mel-cepstra: each coefficient a mean plus two slow sinusoids (periods of 15 to
// 80 frames, i.e. 75 to 400 ms), sizes falling with the index as in real spectra.
std::vector<std::vector<double>> smooth_mel_cepstra(int order, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<double>> frames(kFrames, std::vector<double>(order + 1));
  for (int m = 0; m <= order; ++m) {
    const double scale = m == 0 ? 1.0 : m == 1 ? 0.8 : 0.6 / m;
    const double mean = m == 1 ? rng.uniform(0.5, 1.5) : rng.normal(0.0, scale);
    for (int k = 0; k < 2; ++k) {
      const double amplitude = rng.uniform(0.2, 0.5) * scale;
      const double period = rng.uniform(15, 80);
      const double phase = rng.uniform(0, 2 * std::numbers::pi);
      for (int t = 0; t < kFrames; ++t) {
        frames[t][m] += amplitude * std::sin(2 * std::numbers::pi * t / period + phase);
      }
    }
    for (int t = 0; t < kFrames; ++t) frames[t][m] += mean;
  }
  return frames;
}

class MlsaAgainstSptk : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = std::make_unique<ScratchDir>("mlsa_sptk");
    if (!missing_programs({"sptk"}).empty()) return;  // SetUp says so, test by test
    // A pitch period gliding 90 -> 180 samples (178 -> 89 Hz at 16 kHz), unvoiced (0) for
    // frames 60-89 and 150-169.
    std::vector<double> pitch(kFrames);
    for (int t = 0; t < kFrames; ++t) {
      const bool unvoiced = (t >= 60 && t < 90) || (t >= 150 && t < 170);
      pitch[t] = unvoiced ? 0.0 : 90.0 + 90.0 * t / kFrames;
    }
    write_floats(dir() / "pitch.f", pitch);
    run_checked("sptk excite -p " + std::to_string(kFramePeriod) + " '" +
                (dir() / "pitch.f").string() + "' > '" + (dir() / "pulse.f").string() + "'");
    run_checked("sptk nrand -s 7 -l " + std::to_string(kFrames * kFramePeriod) + " > '" +
                (dir() / "noise.f").string() + "'");
  }
  static void TearDownTestSuite() { scratch_.reset(); }

  void SetUp() override {
    if (oracle_missing(missing_programs({"sptk"}))) return;
  }

  static std::vector<double> excitation(const std::string& kind) {
    return read_float32_as_double(dir() / (kind + ".f"));
  }

  static const fs::path& dir() { return scratch_->path(); }
  static inline std::unique_ptr<ScratchDir> scratch_;
};

struct Case {
  int order;
  double alpha;
  int pade;
  int interpolation;  // 0: mlsadf's default (no -i)
  std::string excitation;
  bool with_gain = true;
};

std::string describe(const Case& c) {
  return "m " + std::to_string(c.order) + " a " + std::to_string(c.alpha).substr(0, 4) + " P " +
         std::to_string(c.pade) + " i " + std::to_string(c.interpolation) + " " + c.excitation +
         (c.with_gain ? "" : " -k");
}

std::string mlsadf_options(const Case& c) {
  std::string options = "-m " + std::to_string(c.order) + " -a " + std::to_string(c.alpha) +
                        " -p " + std::to_string(kFramePeriod) + " -P " + std::to_string(c.pade);
  if (c.interpolation > 0) options += " -i " + std::to_string(c.interpolation);
  if (!c.with_gain) options += " -k";
  return options;
}

MlsaSynthesisOptions our_options(const Case& c) {
  MlsaSynthesisOptions o;
  o.frame_period = kFramePeriod;
  o.interpolation_period = c.interpolation > 0 ? c.interpolation : 1;
  o.pade_order = c.pade;
  o.with_gain = c.with_gain;
  return o;
}

TEST_F(MlsaAgainstSptk, SynthesisEqualsMlsadf) {
  const std::vector<Case> cases = {
      {24, 0.42, 5, 1, "pulse"},  {24, 0.42, 5, 1, "noise"},        {24, 0.42, 4, 1, "pulse"},
      {24, 0.42, 5, 0, "noise"},  {24, 0.55, 5, 1, "pulse"},        {24, 0.55, 4, 1, "noise"},
      {34, 0.42, 5, 1, "pulse"},  {34, 0.42, 4, 1, "noise"},        {34, 0.55, 5, 1, "pulse"},
      {34, 0.55, 5, 1, "noise"},  {34, 0.55, 4, 1, "pulse"},        {34, 0.55, 5, 5, "pulse"},
      {24, 0.42, 4, 40, "noise"}, {34, 0.42, 5, 1, "pulse", false},
  };
  double worst = 0, worst_other = 1;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    auto mc = smooth_mel_cepstra(c.order, 100 + i);
    const fs::path mc_file = dir() / ("mc" + std::to_string(i) + ".f");
    const fs::path out_file = dir() / ("out" + std::to_string(i) + ".f");
    write_frames(mc_file, mc);
    run_checked("sptk mlsadf " + mlsadf_options(c) + " '" + mc_file.string() + "' '" +
                (dir() / (c.excitation + ".f")).string() + "' > '" + out_file.string() + "'");
    const std::vector<double> theirs = read_float32_as_double(out_file);
    const std::vector<double> ours =
        mlsa_synthesis(excitation(c.excitation), mc, c.alpha, our_options(c));
    ASSERT_EQ(ours.size(), theirs.size()) << describe(c);
    ASSERT_EQ(ours.size(), static_cast<std::size_t>((kFrames - 1) * kFramePeriod));
    const double error = relative_rms(ours, theirs);
    std::cout << describe(c) << ": relative RMS difference " << error << "\n";
    // The bar is 1e-4; the measured agreement is SPTK's float output rounding
    // (2.5e-8), so anything above 1e-6 would be a real difference.
    EXPECT_LT(error, 1e-6) << describe(c);
    worst = std::max(worst, error);
    // The comparison can see the Padé order: the other order's filter is measurably off.
    MlsaSynthesisOptions other = our_options(c);
    other.pade_order = 9 - c.pade;
    const double other_error =
        relative_rms(mlsa_synthesis(excitation(c.excitation), mc, c.alpha, other), theirs);
    EXPECT_GT(other_error, 10 * error) << describe(c);
    worst_other = std::min(worst_other, other_error);
  }
  std::cout << "worst relative RMS difference " << worst << "; with the other Pade order at least "
            << worst_other << "\n";
}

// `mlsadf -v` on speech we synthesized: our inverse filter gives SPTK's residual, and that
// residual is the excitation again up to what time-varying coefficients leave: filters that
// change over time do not commute, so the inverse is exact only for constant coefficients
// (unit test); on these fast-moving mel-cepstra it leaves 0.3-0.9 % relative RMS.
TEST_F(MlsaAgainstSptk, InverseEqualsMlsadfV) {
  for (const Case& c : {Case{24, 0.42, 5, 1, "pulse"}, Case{34, 0.55, 5, 1, "noise"},
                        Case{34, 0.55, 4, 1, "pulse", false}}) {
    auto mc = smooth_mel_cepstra(c.order, 7);
    const fs::path mc_file = dir() / "inverse_mc.f";
    write_frames(mc_file, mc);
    const std::vector<double> source = excitation(c.excitation);
    std::vector<double> speech = mlsa_synthesis(source, mc, c.alpha, our_options(c));
    write_floats(dir() / "speech.f", speech);
    run_checked("sptk mlsadf -v " + mlsadf_options(c) + " '" + mc_file.string() + "' '" +
                (dir() / "speech.f").string() + "' > '" + (dir() / "residual.f").string() + "'");
    const std::vector<double> theirs = read_float32_as_double(dir() / "residual.f");
    const std::vector<double> ours = mlsa_inverse_filtering(speech, mc, c.alpha, our_options(c));
    ASSERT_EQ(ours.size(), theirs.size()) << describe(c);
    const double error = relative_rms(ours, theirs);
    const std::vector<double> source_cut(source.begin(), source.begin() + ours.size());
    const double round_trip = relative_rms(ours, source_cut);
    std::cout << describe(c) << " -v: relative RMS difference " << error
              << ", residual vs excitation " << round_trip << "\n";
    EXPECT_LT(error, 1e-6) << describe(c);
    EXPECT_LT(round_trip, 0.02) << describe(c);
  }
}

TEST(MlsaSpeed, Order34Pade5) {
  const int order = 34;
  const int frames = 2000;  // 10 s at 16 kHz
  std::vector<std::vector<double>> mc(frames, std::vector<double>(order + 1));
  Rng rng(3);
  for (auto& frame : mc) {
    for (int m = 0; m <= order; ++m) frame[m] = rng.normal(0.0, m == 0 ? 1.0 : 0.3 / (m + 1));
  }
  std::vector<double> noise(static_cast<std::size_t>(frames) * kFramePeriod);
  for (double& v : noise) v = rng.normal();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<double> y = mlsa_synthesis(noise, mc, 0.55);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "speed (order 34, Pade 5): " << static_cast<double>(y.size()) / seconds
            << " samples/s, " << static_cast<double>(y.size()) / 16000.0 / seconds
            << " x real time at 16 kHz\n";
  EXPECT_EQ(y.size(), static_cast<std::size_t>((frames - 1) * kFramePeriod));
}

}  // namespace
}  // namespace lasyn
