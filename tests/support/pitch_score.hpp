#pragma once

// How well an F0 track agrees with a reference, frame by frame, both 0 where unvoiced.
//
// Two kinds of error are told apart, as in the pitch-tracking literature: a gross error is a
// frame voiced in both whose F0 is more than 20 % off (octave jumps, a wrong harmonic); on the
// other frames voiced in both, the fine error is the difference in cents, 1200 log2(estimate /
// reference). A tracker can have no gross error at all and still be wrong by a steady 15 %
// (242 cents), which only the fine error shows.
#include <cstddef>
#include <vector>

namespace lasyn::testing_support {

// The fine error's limits, set by what a listener would hear, not by what a tracker reaches:
//  - RMS under 50 cents, a quarter tone (3 %): frame-to-frame errors that leave the melody of a
//    laugh as it is, well inside the 20 % that makes an error gross;
//  - the mean signed error, a steady shift of the whole track, within 9 cents (0.5 %), the
//    difference limen of F0 for steady synthetic vowels (Flanagan and Saslow 1958: 0.3-0.5 %).
// A steady 15 % error (242 cents) fails both many times over.
inline constexpr double kFineRmsLimitCents = 50;
inline constexpr double kBiasLimitCents = 9;

struct PitchScore {
  std::size_t frames = 0, both_voiced = 0, gross_errors = 0, voicing_agree = 0;
  double cents = 0, absolute_cents = 0, squared_cents = 0;  // sums over the fine frames

  // Frame i of `estimate` against frame i of `reference`, over the frames both have.
  void add(const std::vector<double>& estimate, const std::vector<double>& reference);
  void count(double estimate, double reference);  // one frame
  void add(const PitchScore& other);

  double gross_error_rate() const;  // of the frames voiced in both
  double voicing_agreement() const;
  std::size_t fine_frames() const { return both_voiced - gross_errors; }
  double mean_cents() const;  // the signed bias: above 0 when the estimate is sharp
  double mean_absolute_cents() const;
  double rms_cents() const;
};

}  // namespace lasyn::testing_support
