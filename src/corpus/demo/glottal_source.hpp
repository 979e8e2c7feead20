#pragma once

#include <cstdint>

#include "core/rng.hpp"

namespace lasyn {

// How the vocal folds of a laughing man vibrate.
struct GlottalOptions {
  // Fraction of each cycle the glottis is open. Modal speech is around 0.5-0.6; laughter
  // vowels are breathy, with longer open phases and so a weaker upper spectrum.
  double open_quotient = 0.72;
  // Standard deviation of each cycle's relative period perturbation: cycle-to-cycle jitter
  // (mean |T[k+1] - T[k]| / T) comes out at about 1.13 times this.
  double jitter = 0.011;
  // Standard deviation of each cycle's amplitude in dB; shimmer likewise is about 1.13 times it.
  double shimmer_db = 0.6;
  // Corner of the one-pole low-pass that adds spectral tilt to the pulses.
  double tilt_hz = 2000;
  // Aspiration noise left while the glottis is closed, relative to its open-phase peak.
  double closed_aspiration = 0.3;
};

// One sample of the source: the pulse train and the turbulence at the glottis, kept apart so
// that the synthesizer can set their ratio (the harmonics-to-noise ratio) phone by phone. The
// aspiration has unit RMS at 16 kHz and the same power per hertz at other rates.
struct GlottalSample {
  double voice = 0;
  double aspiration = 0;
};

// The KLGLOTT88 glottal source (Klatt & Klatt 1990), pulse by pulse: the flow of each cycle is
// a cubic x^2 (1 - x) over the open phase and zero while closed; the output is its derivative
// (which includes lip radiation), averaged over each sample so that the sharp closure does not
// alias. Each cycle draws its own period and amplitude perturbation; the aspiration noise is
// modulated by the cycle, strongest while the glottis is open.
class GlottalSource {
 public:
  explicit GlottalSource(double sample_rate, const GlottalOptions& settings = {});

  // The next sample at fundamental frequency `f0` (Hz, positive). Jitter is drawn per cycle,
  // so over many cycles the pulse rate is exactly the mean of f0.
  GlottalSample next(double f0, Rng& rng);

  // Where in the current cycle the source is, in [0, 1); 0 is the glottal opening.
  double phase() const { return phase_; }
  // Cycles begun so far.
  std::int64_t cycles() const { return cycles_; }

 private:
  void begin_cycle(Rng& rng);
  double flow(double phase) const;

  double sample_rate_;
  GlottalOptions settings_;
  double tilt_pole_;
  double noise_scale_;
  double phase_ = 0;
  double rate_factor_ = 1;
  double amplitude_ = 1;
  double tilt_state_ = 0;
  std::int64_t cycles_ = 0;
};

// The amplitude of harmonic k (1, 2, ...) of GlottalSource's voice output for a steady f0, from
// the Fourier series of the KLGLOTT88 pulse and the tilt's analog response: the line spectrum
// that the vocal tract then shapes, so that loudness can be set before synthesis. (At a given
// rate the digital tilt is a little brighter and the per-sample averaging a little duller; the
// two nearly cancel.)
double pulse_harmonic(const GlottalOptions& settings, int k, double f0);

}  // namespace lasyn
