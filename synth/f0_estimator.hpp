#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace lasyn {

// Settings of F0Estimator. The defaults suit male laughter (F0 200-500 Hz with peaks higher)
// as well as ordinary speech.
struct F0Options {
  double min_f0 = 70;   // Hz, at least 20
  double max_f0 = 600;  // Hz, above min_f0 and at most a quarter of the sample rate
  // Seconds between frames. Frame i is centred on t = i * frame_period, i.e. on sample
  // round(i * frame_period * rate), the way SPTK's `frame` (and so HTS's feature extraction)
  // places its frames.
  double frame_period = 0.005;
  // A frame taken alone is voiced when its highest normalised cross-correlation (NCCF) peak
  // exceeds this; the tracker then trades that evidence against the cost of switching voicing
  // on and off, so isolated frames above it in noise stay unvoiced and weaker frames inside a
  // syllable stay voiced. Typical peaks: white noise 0.15-0.3, breath noise shaped by a
  // formant 0.45 (median), a vowel with noise 4 dB under it 0.7, a clean vowel 0.9 and up.
  // Must be in (0, 1).
  double voicing_threshold = 0.55;
};

// A RAPT-like F0 estimator (Talkin 1995): normalised cross-correlation (NCCF) candidates,
// found on a decimated signal and refined at full rate, then a dynamic-programming tracker
// (synth/pitch_tracking_dp.hpp) that chooses per frame between "unvoiced" and each candidate.
//
// Why RAPT and not SWIPE': laughter's voiced nuclei last 70-150 ms and their F0 moves fast.
// The NCCF needs only a 10 ms window at laughter's F0 (1.5 periods at low F0), so it follows
// those movements and finds voicing in a few periods; SWIPE' needs windows of several periods
// of the lowest F0 (tens of ms at 70 Hz), which smears short nuclei into the breathy /h/
// around them. The tracker takes voicing decisions for whole stretches at once, against an
// explicit price for switching (cheaper where the energy rises or falls), and charges F0 jumps
// quadratically in log F0, so a syllable does not jump an octave for a frame or two while fast
// glides stay cheap. Departures from RAPT, for breathy laughter: longer correlation windows,
// and a peak must rise clearly above the NCCF's dip at shorter lags (pitch_candidates.cpp).
//
// Correlation windows are placed symmetrically about the frame centre for every lag, so an
// estimate belongs to the frame's own instant. (SPTK 3's RAPT, `pitch -a 0`, instead starts its
// window at the frame's sample, so its frame i is centred about one 5 ms frame later; its
// SWIPE', `pitch -a 1`, agrees with this one's timing.)
class F0Estimator {
 public:
  // Throws lasyn::Error unless sample_rate >= 1000 Hz, 20 <= min_f0 < max_f0 <= sample_rate / 4,
  // one frame period spans at least one sample and 0 < voicing_threshold < 1 (all finite).
  F0Estimator(double sample_rate, F0Options options);

  // F0 in Hz per frame, 0 for unvoiced frames. There are ceil(samples / hop) frames, hop being
  // frame_period * sample_rate: every frame whose centre lies inside the signal (as SPTK's
  // `pitch` counts). Samples beyond the ends count as silence. Throws lasyn::Error on a
  // non-finite sample.
  std::vector<double> Run(std::span<const float> samples) const;

  double sample_rate() const { return sample_rate_; }
  const F0Options& options() const { return options_; }

 private:
  double sample_rate_;
  F0Options options_;
  double hop_;  // samples between frame centres, may be fractional
};

}  // namespace lasyn
