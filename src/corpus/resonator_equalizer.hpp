#pragma once

#include <vector>

namespace lasyn {

// Klatt's resonators place their poles at z = e^{sT}, which keeps each formant where it is but
// makes a cascade brighter than the analog tract it models, increasingly so towards the
// Nyquist frequency: by very nearly ((w/2) / sin(w/2))^2 per pole pair, w = 2 pi f / rate, which
// for five formants is +5 dB at 3 kHz at 16 kHz (and +0.5 dB at 44.1 kHz). Undoing that lift
// makes a tract sound the same at every sample rate, only with more or less bandwidth.

// The lift of `pole_pairs` resonators at `frequency` Hz, as a gain factor (>= 1).
double resonator_lift(int pole_pairs, double frequency, double sample_rate);

// Filters `signal` in place with a zero-phase 9-tap FIR whose response is the inverse of the
// lift, fitted by least squares up to 0.42 times the sample rate.
void equalize_resonators(std::vector<double>& signal, int pole_pairs, double sample_rate);

}  // namespace lasyn
