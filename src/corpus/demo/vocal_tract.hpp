#pragma once

#include <array>
#include <vector>

#include "corpus/demo/laugh_plan.hpp"
#include "corpus/demo/resonator.hpp"

namespace lasyn {

// The resonances of one vocal-tract configuration of a male speaker: eight oral formants (F1-F3
// depend on the phone, the others are fixed) plus the nasal pole-zero pair of Klatt (1980). When
// the nasal zero sits on the nasal pole they cancel (an oral sound); pulling the zero up makes the
// antiresonance of a nasal.
struct TractShape {
  static constexpr int kFormants = 8;
  std::array<Resonance, kFormants> formants{};
  Resonance nasal_pole, nasal_zero;
};

// The shape of a voiced phone (a vowel or m). Vowel formants F1-F3 are Peterson & Barney's
// (1952) averages for men; see vocal_tract.cpp for the choices made for the other phones.
TractShape tract_shape(Phone voiced_phone);

// The same tract with the glottis held open, as for /h/: the subglottal coupling damps F1.
TractShape aspirated(TractShape shape);

// The magnitude of the tract's frequency response at `frequency` Hz: that of the analog
// resonators the digital ones model, which is what VocalTract's output has, at any rate, once
// equalize_tract has removed the digital lift.
double tract_gain(const TractShape& shape, double frequency);

// Removes from VocalTract's output the lift of its digital resonators (see
// resonator_equalizer.hpp), as measured on the neutral tract: the lift hardly depends on the
// shape, since it comes mostly from the fixed upper formants.
void equalize_tract(std::vector<double>& signal, double sample_rate);

// A cascade of resonators whose formants glide towards a target with a short time constant,
// so that phone boundaries sound like articulation, not like a switch.
class VocalTract {
 public:
  VocalTract(double sample_rate, const TractShape& initial);

  // Moves the formants `seconds` of the way towards `target` (exponentially, in log
  // frequency) and retunes the resonators; call it every millisecond or so between samples.
  void glide(const TractShape& target, double seconds);

  double process(double x);

  const TractShape& shape() const { return shape_; }

 private:
  void retune();

  double sample_rate_;
  TractShape shape_;
  std::array<Resonator, TractShape::kFormants> formants_;
  Resonator nasal_pole_;
  Antiresonator nasal_zero_;
};

}  // namespace lasyn
