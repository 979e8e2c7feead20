// GCIs and the eigenresidual on speech that is not ours: espeak-ng's Klatt voices, male and
// high female, resampled to 16 kHz by sox. The detector runs on the MLSA residual of our own
// mel-cepstral analysis; the independent reference is the LPC residual that scipy computes
// (order 18, 25 ms Hann frames every 5 ms, autocorrelation method). Checked: nearly every GCI
// sits on the reference residual's strongest peak of its cycle (within 0.5 ms), the GCI count
// matches the cycles the F0 track implies, and the eigenresidual learned from these GCIs is a
// dominant negative spike at the GCI.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/audio_file.hpp"
#include "synth/audio_features.hpp"
#include "synth/eigenresidual.hpp"
#include "synth/glottal_closure.hpp"
#include "synth/mel_cepstrum.hpp"
#include "synth/mlsa_filter.hpp"
#include "tests/support/command.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::missing_python_modules;
using testing_support::oracle_missing;

namespace fs = std::filesystem;
using testing_support::read_float32_as_double;
using testing_support::run_checked;
using testing_support::ScratchDir;

constexpr double kRate = 16000;
constexpr int kFramePeriod = 80;

const char* const kLpcResidual = R"(
import sys
import numpy as np
from scipy.linalg import solve_toeplitz
x = np.fromfile(sys.argv[1], dtype=np.float32).astype(float)
hop, length, order = 80, 400, 18
window = np.hanning(length)
padded = np.concatenate([np.zeros(length), x, np.zeros(length)])
residual = np.zeros_like(x)
for i in range((len(x) + hop - 1) // hop):
    centre = i * hop + length
    frame = padded[centre - length // 2:centre + length // 2] * window
    r = np.correlate(frame, frame, 'full')[length - 1:length + order]
    if r[0] <= 0:
        continue
    r[0] *= 1 + 1e-9
    a = np.concatenate([[1.0], -solve_toeplitz(r[:order], r[1:order + 1])])
    lo, hi = max(0, i * hop - hop // 2), min(len(x), i * hop + hop // 2)
    residual[lo:hi] = np.convolve(padded[lo + length - order:hi + length], a, 'valid')
residual.astype(np.float32).tofile(sys.argv[2])
)";

struct Voice {
  std::string name, options;
};
// espeak-ng's Klatt voices: its default voices sum harmonics, which have no glottal closure to
// find (their residuals are barely skewed, 0.1-0.2, and a third of the cycles' strongest LPC
// residual peaks lie a quarter period away from the MLSA residual's).
const Voice kVoices[] = {{"male", "-v en+klatt"}, {"female_high", "-v en+klatt3 -p 99"}};
const char* const kText = "Ha ha ha! Oh really? That is wonderful news, I can hardly believe it.";

struct Analysed {
  std::vector<float> speech;
  std::vector<double> residual, lpc_residual, f0;
  std::vector<std::size_t> gcis;
};

Analysed analyse(const Voice& voice, const ScratchDir& dir) {
  const std::string base = (dir / voice.name).string();
  run_checked("espeak-ng " + voice.options + " -w '" + base + "_22k.wav' '" + kText + "'");
  run_checked("sox -D '" + base + "_22k.wav' -r 16000 -b 16 -e signed-integer -c 1 '" + base +
              ".wav'");
  Analysed a;
  a.speech = read_audio(base + ".wav", kRate).samples;
  AudioFeatureOptions options;
  options.frame_period = kFramePeriod / kRate;
  const AudioFeatures features = analyse_audio(a.speech, kRate, options);
  a.f0 = features.f0;
  std::vector<std::vector<double>> mcep(features.mel_cepstrum.rows());
  for (std::size_t t = 0; t < mcep.size(); ++t) {
    const auto row = features.mel_cepstrum.row(static_cast<Eigen::Index>(t));
    mcep[t].assign(row.begin(), row.end());
  }
  const std::vector<double> speech(a.speech.begin(), a.speech.end());
  a.residual =
      mlsa_inverse_filtering(speech, mcep, default_alpha(kRate), {.frame_period = kFramePeriod});
  a.gcis = detect_glottal_closures(a.speech, a.residual, kRate, a.f0, kFramePeriod);

  std::FILE* file = std::fopen((base + ".f32").c_str(), "wb");
  std::fwrite(a.speech.data(), sizeof(float), a.speech.size(), file);
  std::fclose(file);
  const std::string script = base + "_lpc.py";
  file = std::fopen(script.c_str(), "w");
  std::fputs(kLpcResidual, file);
  std::fclose(file);
  run_checked("/usr/bin/python3 '" + script + "' '" + base + ".f32' '" + base + ".lpc'");
  a.lpc_residual = read_float32_as_double(base + ".lpc");
  return a;
}

double period_at(const Analysed& a, std::size_t n) {
  const auto frame = static_cast<std::size_t>(std::lround(n / double(kFramePeriod)));
  return kRate / a.f0[frame];
}

TEST(GlottalClosureEspeak, GcisSitOnLpcResidualPeaks) {
  if (oracle_missing(missing_programs({"espeak-ng", "sox"}))) return;
  if (oracle_missing(missing_python_modules({"numpy", "scipy"}))) return;
  const ScratchDir dir("glottal_closure_espeak");
  std::vector<Analysed> analysed;
  for (const Voice& voice : kVoices) {
    const Analysed a = analyse(voice, dir);
    ASSERT_EQ(a.lpc_residual.size(), a.speech.size());
    // The reference's polarity, from its skewness over voiced samples.
    std::vector<double> voiced;
    for (std::size_t n = 0; n < a.speech.size(); ++n) {
      const auto frame = static_cast<std::size_t>(std::lround(n / double(kFramePeriod)));
      if (frame < a.f0.size() && a.f0[frame] > 0) voiced.push_back(a.lpc_residual[n]);
    }
    double mean = 0, third = 0;
    for (double v : voiced) mean += v / voiced.size();
    for (double v : voiced) third += std::pow(v - mean, 3);
    const double sign = third < 0 ? -1 : 1;
    std::size_t on_peak = 0;
    for (std::size_t gci : a.gcis) {
      const auto reach = static_cast<std::size_t>(period_at(a, gci) / 2);
      std::size_t best = gci;
      for (std::size_t n = gci > reach ? gci - reach : 0;
           n <= std::min(a.speech.size() - 1, gci + reach); ++n) {
        if (sign * a.lpc_residual[n] > sign * a.lpc_residual[best]) best = n;
      }
      on_peak += (best > gci ? best - gci : gci - best) <= 8;
    }
    double cycles = 0;
    for (double f : a.f0) cycles += f * kFramePeriod / kRate;
    const double on_peak_rate = static_cast<double>(on_peak) / a.gcis.size();
    const double count_ratio = static_cast<double>(a.gcis.size()) / cycles;
    RecordProperty(voice.name + "_on_peak", std::to_string(on_peak_rate));
    RecordProperty(voice.name + "_count_ratio", std::to_string(count_ratio));
    std::printf("%s: %zu GCIs, %.0f cycles in the F0 track, %.3f on LPC peaks\n",
                voice.name.c_str(), a.gcis.size(), cycles, on_peak_rate);
    EXPECT_GT(on_peak_rate, 0.93) << voice.name;
    EXPECT_NEAR(count_ratio, 1, 0.1) << voice.name;
    analysed.push_back(a);
  }

  std::vector<EigenresidualUtterance> utterances;
  for (const Analysed& a : analysed) {
    utterances.push_back({a.residual, a.gcis, a.f0, static_cast<double>(kFramePeriod)});
  }
  const EigenresidualFit fit = learn_eigenresidual(utterances, kRate);
  const std::vector<double>& w = fit.eigenresidual.waveform;
  const std::size_t n = fit.eigenresidual.period();
  std::printf("eigenresidual: %zu of %zu GCIs framed, first component %.3f of the energy\n",
              fit.frames, fit.gcis, fit.explained_variance);
  RecordProperty("explained_variance", std::to_string(fit.explained_variance));
  EXPECT_GT(fit.frames, 0.8 * fit.gcis);
  EXPECT_EQ(std::min_element(w.begin(), w.end()) - w.begin(), static_cast<std::ptrdiff_t>(n));
  EXPECT_GT(fit.explained_variance, 0.5);
}

}  // namespace
}  // namespace lasyn
