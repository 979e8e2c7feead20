#include "corpus/demo/vocal_tract.hpp"

#include <cmath>

#include "corpus/demo/resonator_equalizer.hpp"

namespace lasyn {
namespace {

// F4 and F5 do not depend much on the vowel; these are Klatt's (1980) defaults for a man.
constexpr double kF4 = 3300, kF5 = 3750;
// Above them, fixed broad resonances a kilohertz apart (from Klatt's F6) stand for the tract's
// higher modes. A cascade truncated at F5 falls off far faster above 4 kHz than a voice does
// (each formant it lacks would have lifted everything below it); these stop below 7.2 kHz, so
// that every supported rate has all of them.
constexpr Resonance kF6{4900, 600}, kF7{5900, 800}, kF8{6900, 1000};
// Laughter vowels are breathy, so the bandwidths are somewhat wider than Klatt's modal values.
constexpr std::array<double, 5> kVowelBandwidths{100, 120, 180, 250, 300};
// Klatt's nasal pole; the nasal zero of an oral sound sits on it and cancels it.
constexpr Resonance kNasalPole{270, 100};
// How fast formants follow their targets: articulatory movements take tens of milliseconds.
constexpr double kGlideTimeConstant = 0.010;

TractShape vowel(double f1, double f2, double f3) {
  const std::array<double, 5> f{f1, f2, f3, kF4, kF5};
  TractShape shape;
  for (int k = 0; k < 5; ++k) shape.formants[k] = {f[k], kVowelBandwidths[k]};
  shape.formants[5] = kF6;
  shape.formants[6] = kF7;
  shape.formants[7] = kF8;
  shape.nasal_pole = shape.nasal_zero = kNasalPole;
  return shape;
}

// The murmur of a closed-mouth /m/: the nasal resonance and a low first formant, both wide
// (the nasal cavity is lossy), weak higher formants, and the antiformant between 750 and
// 1250 Hz (Fujimura 1962).
TractShape nasal_murmur() {
  TractShape shape;
  shape.formants = {{{350, 300}, {1100, 300}, {2200, 300}, {kF4, 300}, {kF5, 350}, kF6, kF7, kF8}};
  shape.nasal_pole = {270, 300};
  shape.nasal_zero = {1000, 200};
  return shape;
}

}  // namespace

TractShape tract_shape(Phone voiced_phone) {
  switch (voiced_phone) {
    case Phone::A: return vowel(730, 1090, 2440);  // P&B "hod"
    case Phone::E: return vowel(530, 1840, 2480);  // P&B "head"
    case Phone::I: return vowel(270, 2290, 3010);  // P&B "heed"
    case Phone::O:
      return vowel(570, 840, 2410);  // P&B "hawed", their closest to /o/
    // Peterson & Barney have no schwa; these are the resonances of a uniform 17.5 cm tube.
    case Phone::Ax: return vowel(500, 1500, 2500);
    case Phone::M: return nasal_murmur();
    default: return vowel(500, 1500, 2500);
  }
}

TractShape aspirated(TractShape shape) {
  shape.formants[0].bandwidth *= 3;
  shape.formants[1].bandwidth *= 1.5;
  return shape;
}

double tract_gain(const TractShape& shape, double frequency) {
  double gain = analog_gain(shape.nasal_pole, frequency) / analog_gain(shape.nasal_zero, frequency);
  for (const Resonance& formant : shape.formants) gain *= analog_gain(formant, frequency);
  return gain;
}

void equalize_tract(std::vector<double>& signal, double sample_rate) {
  const TractShape neutral = tract_shape(Phone::Ax);
  equalize_resonators(signal, neutral.formants, sample_rate);
}

VocalTract::VocalTract(double sample_rate, const TractShape& initial)
    : sample_rate_(sample_rate), shape_(initial) {
  retune();
}

void VocalTract::glide(const TractShape& target, double seconds) {
  const double step = 1 - std::exp(-seconds / kGlideTimeConstant);
  const auto toward = [step](Resonance& r, const Resonance& goal) {
    r.frequency *= std::pow(goal.frequency / r.frequency, step);
    r.bandwidth *= std::pow(goal.bandwidth / r.bandwidth, step);
  };
  for (int k = 0; k < TractShape::kFormants; ++k) toward(shape_.formants[k], target.formants[k]);
  toward(shape_.nasal_pole, target.nasal_pole);
  toward(shape_.nasal_zero, target.nasal_zero);
  retune();
}

double VocalTract::process(double x) {
  double y = nasal_zero_.process(nasal_pole_.process(x));
  for (Resonator& formant : formants_) y = formant.process(y);
  return y;
}

void VocalTract::retune() {
  for (int k = 0; k < TractShape::kFormants; ++k) {
    formants_[k].tune(shape_.formants[k].frequency, shape_.formants[k].bandwidth, sample_rate_);
  }
  nasal_pole_.tune(shape_.nasal_pole.frequency, shape_.nasal_pole.bandwidth, sample_rate_);
  nasal_zero_.tune(shape_.nasal_zero.frequency, shape_.nasal_zero.bandwidth, sample_rate_);
}

}  // namespace lasyn
