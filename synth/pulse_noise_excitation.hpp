#pragma once

// The excitation of the HTS baseline vocoder, as SPTK 3.9's `excite -p P` makes it: a pulse
// train in voiced frames, white Gaussian noise in unvoiced ones, fed to the MLSA filter.
//
// F0 is given per frame (Hz, 0 = unvoiced); frame t covers samples t P .. t P + P - 1, as in
// mlsa_synthesis. A voiced frame's pitch period in samples, T = sample_rate / F0, moves linearly
// from frame t's value to frame t + 1's across the frame (advanced by (T(t+1) - T(t)) / P after
// each sample); when frame t + 1 is unvoiced or missing, frame t keeps its own period.
// A phase counter gains 1 per sample; when it reaches the current period T(n), sample n carries
// a pulse of height sqrt(T(n)) and the counter drops by T(n). Each voiced stretch starts the
// counter at a full period, so its first sample carries a pulse (and, as in `excite`, the second
// comes T - 1 samples later). Pulses of height sqrt(T) every T samples have power 1 per sample,
// like the unit-variance noise: the MLSA filter's gain exp(c(0)) carries all the level.
//
// Where this differs from `excite`: excite treats frame t as voiced only when frames t and t + 1
// both are (a voiced frame before an unvoiced one gets noise), and it writes nothing for the
// last frame; here frame t is voiced exactly when F0(t) > 0 and every frame gives P samples.
// Excite's unvoiced noise is an M-sequence (or its own Gaussian with -n); here it comes from
// lasyn::Rng, so only voiced samples can equal excite's.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace lasyn {

struct ExcitationOptions {
  double sample_rate = 16000;  // Hz
  int frame_period = 80;       // P, samples per F0 frame (>= 1)
  std::uint64_t seed = 1;      // of the noise
};

// One pulse position: the sample and the pitch period (samples) there.
struct PitchMark {
  std::size_t sample = 0;
  double period = 0;
};

// The pulse positions described above, in increasing order. Throws Error if a F0 value is
// negative, not finite or above sample_rate / 2, or on a non-finite or non-positive sample
// rate or a frame period < 1.
std::vector<PitchMark> pitch_marks(std::span<const double> f0, double sample_rate,
                                   int frame_period);

// f0.size() * frame_period samples: sqrt(T) at each pitch mark and 0 elsewhere in voiced
// frames, Rng(seed).normal() in unvoiced frames (drawn in sample order). Errors as pitch_marks.
std::vector<double> pulse_noise_excitation(std::span<const double> f0,
                                           const ExcitationOptions& options = {});

}  // namespace lasyn
