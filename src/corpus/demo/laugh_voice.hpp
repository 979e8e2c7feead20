#pragma once

#include <vector>

#include "core/rng.hpp"
#include "corpus/demo/laugh_plan.hpp"

namespace lasyn {

// The audio of one planned laugh at `sample_rate` Hz (16000 to 192000), exactly
// round(plan.duration * sample_rate) samples, mono, peak below 1.0, over a room-noise floor of
// about -65 dBFS. A formant synthesizer: KLGLOTT88 glottal pulses with jitter, shimmer and
// aspiration for the voiced nuclei at exactly plan.f0_at(t); aspiration noise through the
// tract of the coming vowel for /h/; band-limited ingressive noise for inhalations; a cascade of
// formant resonators gliding between phones. Deterministic: all randomness comes from `rng`.
// Throws Error, naming the plan and the phone, for a plan it cannot sound (times out of order
// or not finite, F0 outside 20-2000 Hz in a voiced phone, levels outside [0, 1]).
std::vector<float> synthesize_laugh_voice(const LaughPlan& plan, double sample_rate, Rng& rng);

}  // namespace lasyn
