#pragma once

#include <complex>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "synth/fft.hpp"

namespace lasyn {

// Plain mel-cepstral analysis as SPTK 3.9's `mcep` performs it (Tokuda, Kobayashi, Masuko and
// Imai 1994): the mel-cepstrum c~(0..M) whose spectrum exp(sum c~(m) z~^-m), z~^-1 the
// first-order all-pass (z^-1 - alpha) / (1 - alpha z^-1), minimises the unbiased estimator of
// the log spectrum (UELS) for a frame's periodogram, found by Newton-Raphson from the frame's
// own warped cepstrum. The iteration, its start and its stopping rule follow mcep's, so the
// same frame and flags give mcep's coefficients (to within 1e-3, measured far closer), and the
// defaults are those of the HTS demo's recipe (`mcep -a 0.42 -m 34 -l 512 -e 1.0E-08`).
struct MelCepstrumOptions {
  int order = 34;       // M (mcep -m); 0 <= M < fft_length / 2
  double alpha = 0.42;  // all-pass constant (mcep -a), |alpha| < 1; see default_alpha()
  // Points of the DFT (mcep -l), a power of two at least the frame's length and above 2 M; 0
  // takes the smallest power of two >= each frame's length (the frame is padded with zeros, as
  // `window -L` does).
  int fft_length = 0;
  int min_iterations = 2;   // mcep -i: the stopping rule is not tested before this iteration
  int max_iterations = 30;  // mcep -j
  // mcep -d: stop once the warped autocorrelation r(0) of periodogram / model spectrum changes
  // by less than this fraction between iterations.
  double threshold = 0.001;
  // mcep -e, added to every periodogram bin. The HTS recipe's 1e-8 keeps silent frames finite
  // (their log spectrum is flat at ln 1e-8); with 0 a bin at exactly zero is an error, as in mcep.
  double small_value = 1e-8;
};

struct MelCepstrumResult {
  std::vector<double> coefficients;  // c~(0) .. c~(M)
  int iterations = 0;                // Newton-Raphson steps taken
  bool converged = false;            // stopped by the threshold, not by max_iterations
};

// Reusable analysis with one set of options; keeps its DFT tables and scratch between frames,
// so one instance serves one thread.
class MelCepstrumAnalyzer {
 public:
  // Throws lasyn::Error on options out of the ranges stated above (the FFT length against the
  // frame is checked per frame when it is 0).
  explicit MelCepstrumAnalyzer(MelCepstrumOptions options);

  // The mel-cepstrum of one windowed frame (at most fft_length samples). Throws lasyn::Error
  // on an empty or over-long frame, a non-finite sample, a zero periodogram bin, a normal
  // matrix that is not positive definite or a non-finite result.
  MelCepstrumResult analyse(std::span<const double> windowed_frame);

  // The mel-cepstrum of a power spectrum given on bins 0 .. N / 2 of an N-point DFT, as
  // `mcep -q 4 -l N` reads it: the bins stand in for the periodogram (small_value added, the
  // negative frequencies their mirror image), so a spectrum on the periodogram's scale (for
  // instance a SpectralEnvelopeAnalyzer envelope) gives a mel-cepstrum on the frame path's
  // scale. N must be a power of two above 2 M and equal fft_length when that is not 0. Throws
  // lasyn::Error on a bin count that does not fit, a negative or non-finite bin, a zero bin
  // (small_value 0) or a failed iteration as analyse() does.
  //
  // The full UELS iteration suits an envelope: UELS is the Itakura-Saito divergence between
  // spectrum and model, which an envelope without the periodogram's zeros between harmonics
  // makes smooth and quickly minimised (a few Newton steps), and it keeps the arithmetic mean
  // power, so c~(0) agrees with the frame path's on stationary sounds. max_iterations 0 (mcep
  // -j 0, the HTS STRAIGHT recipe's choice) stops at the warped cepstrum of the log spectrum,
  // a least-squares fit of the log spectrum that weights valleys as much as peaks and keeps
  // the geometric mean (on speech envelopes 0.5 dB of distortion from the full fit, c~(0)
  // 0.03 lower; the full fit costs about 3 Newton steps, 4 times the work).
  MelCepstrumResult analyse_power_spectrum(std::span<const double> power);

  const MelCepstrumOptions& options() const { return options_; }

 private:
  void prepare(std::size_t fft_length);
  // The Newton-Raphson fit to a periodogram on all of fft_'s bins (prepared).
  MelCepstrumResult fit(const std::vector<double>& periodogram);

  MelCepstrumOptions options_;
  std::optional<Fft> fft_;  // for the last frame's FFT length
  std::vector<std::complex<double>> buffer_;
};

// One frame, one call: MelCepstrumAnalyzer(options).analyse(frame).coefficients.
std::vector<double> mel_cepstrum(std::span<const double> windowed_frame,
                                 const MelCepstrumOptions& options = {});

// The windows of SPTK's `window -w`, scaled as its `-n` asks.
enum class SptkWindow { Blackman = 0, Hamming = 1 };
enum class WindowNormalisation { None = 0, Power = 1, Magnitude = 2 };

// `window -l length -w type -n normalisation`'s window: Blackman 0.42 - 0.5 cos x + 0.08 cos 2x
// or Hamming 0.54 - 0.46 cos x, x = 2 pi i / (length - 1), divided by sqrt(sum w^2) (Power, the
// tool's default, so a frame's periodogram measures its power per sample) or by sum w.
// Throws lasyn::Error unless length >= 2.
std::vector<double> sptk_window(std::size_t length, SptkWindow type = SptkWindow::Blackman,
                                WindowNormalisation normalisation = WindowNormalisation::Power);

// The frames `frame -l length -p period` cuts: ceil(samples / period) frames, frame i holding
// samples i * period - length / 2 (integer division) onwards, zero beyond the signal's ends,
// so frame i is centred on sample i * period. Throws lasyn::Error unless length, period >= 1.
std::vector<std::vector<double>> sptk_frames(std::span<const double> samples, std::size_t length,
                                             std::size_t period);
// Frame `index` of those alone, into `out` (resized to `length`): for analysing a long signal
// without holding all of its frames.
void sptk_frame(std::span<const double> samples, std::size_t index, std::size_t length,
                std::size_t period, std::vector<double>& out);

// The all-pass constant HTS recipes pair with a sample rate, the one that makes the warped
// frequency axis follow the mel scale best: 8 kHz 0.31, 10 kHz 0.35, 12 kHz 0.37, 16 kHz 0.42,
// 22.05 kHz 0.45, 32 kHz 0.45, 44.1 kHz 0.53, 48 kHz 0.55. Throws lasyn::Error for other rates.
double default_alpha(double sample_rate);

}  // namespace lasyn
