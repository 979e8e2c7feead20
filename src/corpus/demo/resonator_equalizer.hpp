#pragma once

#include <span>
#include <vector>

#include "corpus/demo/resonator.hpp"

namespace lasyn {

// Klatt's resonators place their poles at z = e^{sT}, which keeps each formant where it is but
// makes a cascade brighter than the analog resonators it models, increasingly so towards the
// Nyquist frequency: each pole pair adds very nearly ((w/2) / sin(w/2))^2, w = 2 pi f / rate,
// so five formants are 5 dB too bright at 3 kHz at 16 kHz (0.5 dB at 44.1 kHz). Undoing that
// lift makes a sound the same at every sample rate, only with more or less bandwidth.

// The lift of a cascade of resonators at `frequency` Hz: digital over analog response.
double resonator_lift(std::span<const Resonance> cascade, double frequency, double sample_rate);

// Filters `signal` in place with a zero-phase 9-tap FIR whose response is the inverse of the
// cascade's lift, fitted by least squares up to 0.42 times the sample rate.
void equalize_resonators(std::vector<double>& signal, std::span<const Resonance> cascade,
                         double sample_rate);

}  // namespace lasyn
