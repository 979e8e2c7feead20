#pragma once

// SPTK 3's pitch trackers as an independent oracle of F0.
#include <filesystem>
#include <vector>

namespace lasyn::testing_support {

enum class SptkPitch { Rapt = 0, Swipe = 1 };

// `sptk pitch -a ALGORITHM` on mono samples: F0 in Hz per frame of `shift` samples, aligned so
// that frame i is centred on sample i * shift as in lasyn and HTS, 0 when unvoiced. SPTK's RAPT
// starts each analysis window at its frame's sample, so its frame i describes the signal about
// one frame later (measured on chirps in f0_estimator_sptk_test); its SWIPE' frames are centred.
// RAPT's thresholds assume 16-bit sample values, so the signal is scaled to that range.
// `scratch` is a directory for the temporary files.
std::vector<double> sptk_pitch(const std::vector<float>& samples, double rate, SptkPitch algorithm,
                               const std::filesystem::path& scratch, int shift = 80,
                               double min_f0 = 80, double max_f0 = 700);

}  // namespace lasyn::testing_support
