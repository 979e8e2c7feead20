// The pulse vocoder against SPTK 3.9's HTS pipeline `excite -p P pitch | mlsadf -P 5 -m M -a A
// -p P mcep` on real mel-cepstra: espeak-ng speech resampled to 16 kHz by sox, analysed by
// analyse_audio (CheapTrick, the default), rounded to float as SPTK reads them. F0 is voiced in
// every frame, so the pulse train is deterministic and excite's own; pitch periods are floats
// whose F0 converts back to the same period, so both start each frame from the same value.
// Excite writes nothing for the last frame (it gets the last period once more) and mlsadf
// stops where the last frame only ends the interpolation, so SPTK gives (T - 1) P samples and
// the vocoder T P: the first (T - 1) P must agree (relative RMS < 1e-4, the bar; float output
// rounding makes it ~1e-7). The vocoder's MLSA filter uses the 5th-order Padé form, as
// hts_engine does; mlsadf's default -P 4 differs from it by 0.6 % relative RMS on these
// mel-cepstra (c(1) reaches 3), so the pipeline names -P 5.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "formats/audio_file.hpp"
#include "synth/audio_features.hpp"
#include "synth/mel_cepstrum.hpp"
#include "synth/vocoder.hpp"
#include "tests/support/command.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/relative_rms.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/sptk_period.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;

using testing_support::exact_period;
using testing_support::read_float32_as_double;
using testing_support::relative_rms;
using testing_support::run_checked;
using testing_support::ScratchDir;
using testing_support::write_float32;

namespace fs = std::filesystem;

constexpr double kRate = 16000;
constexpr int kFramePeriod = 80;

class VocoderAgainstSptk : public ::testing::Test {
 protected:
  void SetUp() override {
    if (oracle_missing(missing_programs({"sptk", "espeak-ng", "sox"}))) return;
  }

  // Mel-cepstra of espeak-ng speech at this order, float-rounded and written for mlsadf.
  Eigen::MatrixXd speech_mel_cepstra(int order, const fs::path& file) const {
    const std::string base = (dir_ / "speech").string();
    if (!fs::exists(base + ".wav")) {
      run_checked("espeak-ng -w '" + base + "_22k.wav' 'Ha ha ha! Oh, that is wonderful.'");
      run_checked("sox -D '" + base + "_22k.wav' -r 16000 -b 16 -e signed-integer -c 1 '" + base +
                  ".wav'");
    }
    AudioFeatureOptions options;
    options.frame_period = kFramePeriod / kRate;
    options.order = order;
    options.threads = 1;
    const AudioFeatures features =
        analyse_audio(read_audio(base + ".wav", kRate).samples, kRate, options);
    Eigen::MatrixXd mc = features.mel_cepstrum;
    std::vector<float> flat;
    for (Eigen::Index t = 0; t < mc.rows(); ++t) {
      for (Eigen::Index m = 0; m < mc.cols(); ++m) {
        flat.push_back(static_cast<float>(mc(t, m)));
        mc(t, m) = flat.back();
      }
    }
    write_float32(file, flat);
    return mc;
  }

  ScratchDir dir_{"vocoder_sptk"};
};

struct Case {
  int order;
  double alpha;
  const char* pitch;  // "constant" or "gliding"
};

// Pitch periods in samples, one per frame: 133.33 (120 Hz) held, or a smooth glide between
// 55 and 145 samples (290 to 110 Hz) with a slow vibrato.
std::vector<float> periods(const std::string& kind, std::size_t frames) {
  std::vector<float> p(frames);
  for (std::size_t t = 0; t < frames; ++t) {
    const double x = static_cast<double>(t) / static_cast<double>(frames);
    p[t] = kind == "constant"
               ? 133.33f
               : static_cast<float>(100 + 45 * std::sin(2 * std::numbers::pi * 1.5 * x) +
                                    4 * std::sin(2 * std::numbers::pi * t / 40.0));
    p[t] = exact_period(kRate, p[t]);
  }
  return p;
}

TEST_F(VocoderAgainstSptk, PulseVocoderEqualsExciteThroughMlsadf) {
  const Case cases[] = {{34, 0.42, "constant"}, {34, 0.42, "gliding"}, {24, 0.42, "gliding"}};
  for (const Case& c : cases) {
    const std::string name = std::to_string(c.order) + "_" + c.pitch;
    const fs::path mc_file = dir_ / ("mc" + name + ".f"), pitch_file = dir_ / "pitch.f",
                   out_file = dir_ / "out.f";
    const Eigen::MatrixXd mc = speech_mel_cepstra(c.order, mc_file);
    const auto frames = static_cast<std::size_t>(mc.rows());
    ASSERT_GT(frames, 200u);
    std::vector<float> pitch = periods(c.pitch, frames);
    std::vector<double> f0;
    for (float p : pitch) f0.push_back(kRate / p);
    pitch.push_back(pitch.back());  // excite's last frame is not written
    write_float32(pitch_file, pitch);
    const auto sptk_pipeline = [&](int pade) {
      run_checked("sptk excite -p " + std::to_string(kFramePeriod) + " '" + pitch_file.string() +
                  "' | sptk mlsadf -P " + std::to_string(pade) + " -m " + std::to_string(c.order) +
                  " -a " + std::to_string(c.alpha) + " -p " + std::to_string(kFramePeriod) + " '" +
                  mc_file.string() + "' > '" + out_file.string() + "'");
      return read_float32_as_double(out_file);
    };
    const std::vector<double> theirs = sptk_pipeline(5);

    VocoderOptions options;
    options.sample_rate = kRate;
    options.frame_period = kFramePeriod;
    options.alpha = c.alpha;
    options.excitation = Excitation::Pulse;
    const std::vector<double> ours = vocode(mc, f0, options);
    ASSERT_EQ(ours.size(), frames * kFramePeriod) << name;
    ASSERT_EQ(theirs.size(), (frames - 1) * kFramePeriod) << name;
    const double error = relative_rms(ours, theirs);
    // The comparison tells slightly different filters apart: mlsadf's default Padé order, and
    // our own filter at another alpha.
    const double pade4 = relative_rms(ours, sptk_pipeline(4));
    options.alpha = c.alpha - 0.01;
    const double other_alpha = relative_rms(vocode(mc, f0, options), theirs);
    std::cout << name << ": " << frames << " frames, relative RMS difference " << error
              << " (against -P 4: " << pade4 << "; alpha - 0.01: " << other_alpha << ")\n";
    EXPECT_LT(error, 1e-4) << name;
    EXPECT_GT(pade4, 100 * error) << name;
    EXPECT_GT(other_alpha, 100 * error) << name;
  }
}

}  // namespace
}  // namespace lasyn
