#include "corpus/vocal_tract.hpp"

#include <cmath>

namespace lasyn {
namespace {

// F4 and F5 do not depend much on the vowel; these are Klatt's (1980) defaults for a man.
constexpr double kF4 = 3300, kF5 = 3750;
// Laughter vowels are breathy, so the bandwidths are somewhat wider than Klatt's modal values.
constexpr std::array<double, TractShape::kFormants> kVowelBandwidths{100, 120, 180, 250, 300};
// Klatt's nasal pole; the nasal zero of an oral sound sits on it and cancels it.
constexpr double kNasalPole = 270, kNasalPoleBandwidth = 100;
// The antiformant of /m/ lies between 750 and 1250 Hz (Fujimura 1962).
constexpr double kNasalZeroOfM = 1000;
// How fast formants follow their targets: articulatory movements take tens of milliseconds.
constexpr double kGlideTimeConstant = 0.010;

TractShape vowel(double f1, double f2, double f3) {
  return {{f1, f2, f3, kF4, kF5}, kVowelBandwidths, kNasalPole};
}

}  // namespace

TractShape tract_shape(Phone voiced_phone) {
  switch (voiced_phone) {
    case Phone::A:
      return vowel(730, 1090, 2440);  // P&B "hod"
    case Phone::E:
      return vowel(530, 1840, 2480);  // P&B "head"
    case Phone::I:
      return vowel(270, 2290, 3010);  // P&B "heed"
    case Phone::O:
      return vowel(570, 840, 2410);  // P&B "hawed", their closest to /o/
    // Peterson & Barney have no schwa; these are the resonances of a uniform 17.5 cm tube.
    case Phone::Ax:
      return vowel(500, 1500, 2500);
    // The murmur of a closed-mouth /m/: a low, narrow first resonance, weak and wide higher
    // ones, and the nasal antiresonance.
    case Phone::M:
      return {{250, 1100, 2200, kF4, kF5}, {60, 300, 300, 300, 350}, kNasalZeroOfM};
    default:
      return vowel(500, 1500, 2500);
  }
}

TractShape aspirated(TractShape shape) {
  shape.bandwidth[0] *= 3;
  shape.bandwidth[1] *= 1.5;
  return shape;
}

VocalTract::VocalTract(double sample_rate, const TractShape& initial)
    : sample_rate_(sample_rate), shape_(initial) {
  retune();
}

void VocalTract::glide(const TractShape& target, double seconds) {
  const double step = 1 - std::exp(-seconds / kGlideTimeConstant);
  const auto toward = [step](double& value, double goal) { value *= std::pow(goal / value, step); };
  for (int k = 0; k < TractShape::kFormants; ++k) {
    toward(shape_.frequency[k], target.frequency[k]);
    toward(shape_.bandwidth[k], target.bandwidth[k]);
  }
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
    formants_[k].tune(shape_.frequency[k], shape_.bandwidth[k], sample_rate_);
  }
  nasal_pole_.tune(kNasalPole, kNasalPoleBandwidth, sample_rate_);
  nasal_zero_.tune(shape_.nasal_zero, kNasalPoleBandwidth, sample_rate_);
}

}  // namespace lasyn
