#pragma once

// SPTK 3's pitch trackers as an independent oracle, and the scores the product's F0 figures
// use, shared by the integration tests.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace lasyn::testing_support {

enum class SptkPitch { Rapt = 0, Swipe = 1 };

// `sptk pitch -a ALGORITHM` on mono samples: F0 in Hz per frame of `shift` samples, aligned so
// that frame i is centred on sample i * shift as in lasyn and HTS, 0 when unvoiced. SPTK's RAPT
// starts each analysis window at its frame's sample, so its frame i describes the signal about
// one frame later (measured on chirps in f0_estimator_sptk_test); its SWIPE' frames are centred.
// RAPT's thresholds assume 16-bit sample values, so the signal is scaled to that range.
// `scratch` is a directory for the temporary files.
inline std::vector<double> sptk_pitch(const std::vector<float>& samples, double rate,
                                      SptkPitch algorithm, const std::filesystem::path& scratch,
                                      int shift = 80, double min_f0 = 80, double max_f0 = 700) {
  std::filesystem::create_directories(scratch);
  const std::filesystem::path in = scratch / "pitch_in.f32", out = scratch / "pitch_out.f32";
  {
    std::ofstream file(in, std::ios::binary);
    for (float x : samples) {
      const float scaled = x * 32768.0f;
      file.write(reinterpret_cast<const char*>(&scaled), sizeof scaled);
    }
  }
  const std::string command = "sptk pitch -a " + std::to_string(static_cast<int>(algorithm)) +
                              " -s " + std::to_string(rate / 1000.0) + " -p " +
                              std::to_string(shift) + " -L " + std::to_string(min_f0) + " -H " +
                              std::to_string(max_f0) + " -o 1 '" + in.string() + "' > '" +
                              out.string() + "'";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
  std::ifstream file(out, std::ios::binary);
  std::vector<double> f0;
  float value;
  while (file.read(reinterpret_cast<char*>(&value), sizeof value)) f0.push_back(value);
  if (algorithm == SptkPitch::Rapt && !f0.empty()) {
    f0.insert(f0.begin(), 0.0);
    f0.pop_back();
  }
  return f0;
}

// Frame-by-frame agreement of an F0 track with a reference, both 0 where unvoiced.
struct PitchScore {
  std::size_t frames = 0, both_voiced = 0, gross_errors = 0, voicing_agree = 0;

  void add(const std::vector<double>& estimate, const std::vector<double>& reference) {
    const std::size_t n = std::min(estimate.size(), reference.size());
    frames += n;
    for (std::size_t i = 0; i < n; ++i) {
      const bool voiced = estimate[i] > 0, reference_voiced = reference[i] > 0;
      voicing_agree += voiced == reference_voiced;
      if (voiced && reference_voiced) {
        ++both_voiced;
        gross_errors += std::abs(estimate[i] - reference[i]) > 0.2 * reference[i];
      }
    }
  }
  double gross_error_rate() const {
    return both_voiced ? double(gross_errors) / double(both_voiced) : 1.0;
  }
  double voicing_agreement() const { return frames ? double(voicing_agree) / double(frames) : 0.0; }
};

}  // namespace lasyn::testing_support
