#pragma once

// A pitch-adaptive spectral envelope, after Morise's CheapTrick (Speech Communication 67, 2015).
// A fixed 25 ms window resolves the harmonics of a voice at 300-500 Hz, and a mel-cepstrum of
// that periodogram follows the harmonics; CheapTrick instead removes the periodicity in three
// steps, for a frame centred on a sample with fundamental F0 (period T0 = fs / F0 samples):
//
//  1. Window: a Hann window spanning three periods, w(t) = 0.5 + 0.5 cos(2 pi t / (3 T0)) for
//     |t| <= 1.5 T0 (2 round(1.5 T0) + 1 samples), divided by sqrt(sum w^2) as SPTK's
//     `window -n 1` does, and the periodogram P(k) = |DFT(x w)(k)|^2. With that normalisation
//     the periodogram measures power per sample per bin, the scale of `MelCepstrumAnalyzer`'s
//     periodogram: stationary noise of variance s^2 has E[P(k)] = s^2, and a harmonic of
//     amplitude A (power A^2 / 2, shared by +-f over one F0 band each) stands for a level of
//     A^2 T0 / 4, so unit pulses every T0 samples (power 1 / T0) through a filter H have the
//     envelope |H(f)|^2 / T0. A harmonic signal has nothing below F0, so in voiced frames the bins
//     below F0 are replaced by the mirror image of those above it, P(f) = P(2 F0 - f), which keeps
//     the harmonic pattern (and so the next steps' cancellation of it) down to 0 Hz. (WORLD's
//     CheapTrick adds the fold P(F0 - f) instead, which doubles a noise floor there.)
//  2. Linear smoothing: P~(f) = (3 / (2 F0)) * integral of P over [f - F0 / 3, f + F0 / 3]
//     (the bins taken as constant over their width, the spectrum reflected about 0 and
//     fs / 2), which flattens the ripple left between the window's harmonic lobes.
//  3. Cepstral liftering of log(P~ + small_value): c(q) times the smoothing lifter
//     sin(pi F0 q / fs) / (pi F0 q / fs) (a rectangular smoothing one F0 wide on the log
//     axis) and the compensation lifter q0 + 2 q1 cos(2 pi F0 q / fs), q0 = 1.18, q1 = -0.09,
//     which restores the harmonics' level that the smoothing lowered; both are 1 at q = 0, so
//     the mean log level is kept. The envelope is exp(DFT of the liftered cepstrum).
//
// Unvoiced frames (F0 == 0) are analysed as F0 = unvoiced_f0 (500 Hz, CheapTrick's default):
// a 6 ms window, with no mirroring below F0. Noise keeps the scale of step 1 up to the bias
// of a log taken after little averaging: for white noise the envelope's mean log is 1.6-1.7 dB
// below s^2, its mean over frames within -1.4..+0.4 dB of s^2 in every bin, and the c~(0) of
// its mel-cepstrum within 0.06 of plain mcep's (unit tests). The result has fft_length / 2 + 1
// bins, bin k at k fs / fft_length Hz, ready for `MelCepstrumAnalyzer::analyse_power_spectrum`.

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "synth/fft.hpp"

namespace lasyn {

struct SpectralEnvelopeOptions {
  double sample_rate = 16000;  // Hz, >= 1000
  // Lowest F0 a voiced frame may have (Hz, > 0): the FFT must hold its 3-period window.
  double min_f0 = 70;
  double unvoiced_f0 = 500;  // Hz, the F0 analysed in frames given F0 == 0; >= min_f0
  // Points of the DFT, a power of two holding the window of min_f0; 0 takes the smallest such
  // power of two (1024 at 16 and 22.05 kHz, 4096 at 48 kHz, for 70 Hz).
  int fft_length = 0;
  // Added to the smoothed spectrum before its log (> 0), so silence stays finite; 1e-12 is
  // 120 dB below a full-scale sine on a [-1, 1] scale and 40 dB below mcep's -e 1e-8.
  double small_value = 1e-12;
};

// One analysis setup; keeps its DFT tables and scratch between frames, so one instance serves
// one thread (make one per thread of a parallel loop).
class SpectralEnvelopeAnalyzer {
 public:
  // Throws lasyn::Error on options out of the ranges above, or an FFT length that does not
  // hold the window of min_f0 or exceeds 2^20.
  explicit SpectralEnvelopeAnalyzer(SpectralEnvelopeOptions options);

  // The envelope (fft_length / 2 + 1 bins) of the frame centred on samples[centre] (samples
  // beyond the signal's ends count as zero) for fundamental f0 Hz, 0 for unvoiced, into
  // `envelope`. Throws lasyn::Error on an empty signal, a centre beyond it, an f0 that is not
  // finite, negative, in (0, min_f0) or above sample_rate / 4, or a non-finite sample in the
  // window.
  void analyse(std::span<const double> samples, std::size_t centre, double f0,
               std::vector<double>& envelope);
  std::vector<double> analyse(std::span<const double> samples, std::size_t centre, double f0);

  std::size_t fft_length() const { return fft_.size(); }
  const SpectralEnvelopeOptions& options() const { return options_; }

 private:
  void periodogram(std::span<const double> samples, std::size_t centre, double f0);
  void mirror_below_f0(double f0);
  void smooth(double f0);
  void lifter(double f0, std::vector<double>& envelope);

  SpectralEnvelopeOptions options_;
  Fft fft_;
  std::vector<std::complex<double>> buffer_;
  std::vector<double> window_, power_, scratch_, smoothed_;
};

// The envelope of every frame of a signal, framed as SPTK's `frame -p period` does: frame i
// centred on sample i * period, ceil(samples / period) frames, zeros beyond the ends; f0[i]
// is frame i's F0 (0 unvoiced). Frames are analysed in parallel on `threads` threads (0: one
// per core); the result does not depend on the count. Throws lasyn::Error on an empty signal,
// period 0, an f0 count other than the frame count, or whatever the analyser rejects.
std::vector<std::vector<double>> spectral_envelopes(std::span<const double> samples,
                                                    std::span<const double> f0, std::size_t period,
                                                    const SpectralEnvelopeOptions& options,
                                                    unsigned threads = 0);

}  // namespace lasyn
