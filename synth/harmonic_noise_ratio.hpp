#pragma once

// Buzziness of voiced audio: the harmonic-to-noise ratio (HNR) in a band above a cutoff, such
// as a vocoder's maximum voiced frequency (4 kHz). A pulse-excited vocoder is fully harmonic
// there (high HNR, buzzy); natural voice and a deterministic-plus-stochastic excitation mix in
// noise (lower HNR).
//
// One frame, centred on sample c with fundamental F0:
// - a Hann window of N = round(periods * rate / F0) samples, w(n) = 0.5 - 0.5 cos(2 pi (n + 1)
//   / (N + 1)), n = 0..N-1, over samples c - N/2 (integer division) onwards, zero beyond the
//   signal's ends;
// - the periodogram |X(k)|^2 of a zero-padded FFT of L points, the smallest power of two
//   >= 4 N, so each harmonic spacing spans at least 4 * periods bins;
// - the bins with cutoff <= f <= upper are split by their distance d = |f / F0 - round(f / F0)|
//   to the nearest harmonic: harmonic if d < half_width, noise otherwise;
// - HNR = 10 log10(sum of harmonic bins / sum of noise bins) dB.
// This is a ratio of band energies, not an estimate of the harmonic and noise powers
// themselves: noise inside the harmonic bands counts as harmonic and a harmonic's leakage
// outside them as noise. With components of power H (harmonic) and N (white noise) in the band,
// HNR ~= 10 log10((H + 2 h N) / ((1 - 2 h) N)), h = half_width: white noise reads 0 dB at the
// default h = 1/4, and a pure harmonic signal reads the window's ceiling (about 22 dB with 6
// periods: the Hann main lobe is +-2 F0 / periods wide and its flanks leak past +-F0 / 4).
//
// Why 6 periods: with 4 the main lobe (+-F0 / 2) fills the space between harmonics and pure
// harmonics read only about 11 dB; longer windows raise the ceiling but smear the high
// harmonics when F0 glides, as it does fast in laughter.
//
// Over a whole signal, frame i of an F0 track (0 = unvoiced) is centred on sample i * hop and
// the per-frame HNRs in dB of the voiced frames are averaged, each frame counting equally
// whatever its level (as Praat's mean harmonicity does), so quiet voiced onsets count as much
// as the loud nucleus.

#include <cstddef>
#include <optional>
#include <span>

namespace lasyn {

struct HarmonicNoiseOptions {
  double cutoff = 4000;      // Hz, lower edge of the measured band, > 0
  double upper = 0;          // Hz, upper edge, above cutoff and at most rate / 2; 0 takes rate / 2
  double periods = 6;        // window length in F0 periods, 1..64
  double half_width = 0.25;  // half-width of a harmonic band, a fraction of F0 in (0, 0.5)
};

// HNR in dB of the frame centred on sample `centre` with fundamental `f0` Hz; nullopt when the
// band holds no energy in its harmonic or in its noise bins (a silent window). Throws
// lasyn::Error unless rate >= 1000 Hz, 20 <= f0 < rate / 2, centre < samples, the options are
// in range (all finite) and the window's samples are finite.
std::optional<double> harmonic_noise_ratio(std::span<const float> samples, double sample_rate,
                                           std::size_t centre, double f0,
                                           const HarmonicNoiseOptions& options = {});

// Per-frame HNRs pooled by frame; sums, so that utterances can be added together.
struct HarmonicNoiseTotals {
  double hnr_db_sum = 0;          // over `frames`
  std::size_t frames = 0;         // voiced frames measured
  std::size_t silent_frames = 0;  // voiced frames skipped because their window was silent

  HarmonicNoiseTotals& operator+=(const HarmonicNoiseTotals& other);
  double mean_db() const;  // NaN without frames
};

// The HNRs of the voiced frames (f0[i] > 0) of a track whose frame i is centred on sample
// i * hop. Throws lasyn::Error as harmonic_noise_ratio does, and also on a hop of 0, a negative
// or non-finite F0, a non-finite sample anywhere, or a track whose last frame lies past the
// signal's end.
HarmonicNoiseTotals harmonic_noise_ratio_track(std::span<const float> samples, double sample_rate,
                                               std::span<const double> f0, std::size_t hop,
                                               const HarmonicNoiseOptions& options = {});

}  // namespace lasyn
