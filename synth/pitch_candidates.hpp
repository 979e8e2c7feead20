#pragma once

#include <cstddef>
#include <span>

#include "synth/f0_estimator.hpp"
#include "synth/pitch_tracking_dp.hpp"

namespace lasyn {

// The RAPT-style front end of F0Estimator. For frame i (centred on sample round(i * hop),
// i < frames), the peaks of the normalised cross-correlation (NCCF) between the signal just
// before and just after the centre: found at a rate of about eight samples per period of
// max_f0, refined at full rate, each priced 1 - nccf tilted towards short lags; the price of
// the frame being unvoiced, which sets the voicing threshold; and the prices of switching
// voicing on or off there, lower where the energy rises or falls. `options` must satisfy
// F0Estimator's checks and every frame centre must lie within the signal (frames at most
// ceil(samples / hop)); a non-finite sample throws lasyn::Error.
PitchLattice find_pitch_candidates(std::span<const float> samples, double sample_rate,
                                   const F0Options& options, std::size_t frames);

}  // namespace lasyn
