#pragma once

namespace lasyn {

struct Resonance {
  double frequency = 0, bandwidth = 0;  // Hz
};

// The response at `at` Hz of the analog pole pair a Resonator models, normalised to unit gain at
// 0 Hz: (F^2 + B^2/4) / |F^2 + B^2/4 - f^2 + j B f|. The antiresonator's is its inverse.
double analog_gain(const Resonance& r, double at);

// Klatt's (1980) second-order digital resonator, the building block of a formant synthesizer:
// y[n] = A x[n] + B y[n-1] + C y[n-2], a pole pair at `frequency` with 3 dB bandwidth
// `bandwidth` (Hz), normalized to unit gain at 0 Hz so that cascading resonators does not
// change the overall level. Retuning keeps the state, so formants can move while sound flows
// through without clicks.
class Resonator {
 public:
  // A resonator that passes its input unchanged until tuned.
  Resonator() = default;
  Resonator(double frequency, double bandwidth, double sample_rate) {
    tune(frequency, bandwidth, sample_rate);
  }

  void tune(double frequency, double bandwidth, double sample_rate);

  double process(double x) {
    const double y = a_ * x + b_ * y1_ + c_ * y2_;
    y2_ = y1_;
    y1_ = y;
    return y;
  }

  // The magnitude of the frequency response at `frequency` Hz, from the coefficients.
  double gain_at(double frequency, double sample_rate) const;

 private:
  double a_ = 1, b_ = 0, c_ = 0;
  double y1_ = 0, y2_ = 0;
};

// Klatt's antiresonator, the inverse of a resonator: a zero pair (an antiformant), as the nasal
// cavity puts into the spectrum of /m/. Its FIR form has no feedback, so any retuning is safe.
class Antiresonator {
 public:
  Antiresonator() = default;
  Antiresonator(double frequency, double bandwidth, double sample_rate) {
    tune(frequency, bandwidth, sample_rate);
  }

  void tune(double frequency, double bandwidth, double sample_rate);

  double process(double x) {
    const double y = a_ * x + b_ * x1_ + c_ * x2_;
    x2_ = x1_;
    x1_ = x;
    return y;
  }

  double gain_at(double frequency, double sample_rate) const;

 private:
  double a_ = 1, b_ = 0, c_ = 0;
  double x1_ = 0, x2_ = 0;
};

}  // namespace lasyn
