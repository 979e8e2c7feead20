#pragma once

// Glottal closure instants (GCIs): the sample at which each glottal cycle closes, the instant
// of the strongest excitation of the vocal tract, where the prediction residual of speech has
// its sharp peak. Pitch-synchronous analysis (the DSM eigenresidual, synth/eigenresidual.hpp)
// cuts its frames around them.
//
// The detector is SEDREAMS (Drugman and Dutoit 2009), which finds one interval per period in a
// smooth signal and the GCI in the residual inside it:
//  1. The mean-based signal y(n) = sum_m w(m) x(n + m) / sum_m w(m), w a Blackman window of
//     2 h + 1 samples with 2 h + 1 ~ 1.75 T0(n), T0(n) the local period from the F0 track
//     (linear between frame centres). Such a window passes the fundamental and removes the
//     harmonics, so y oscillates once per period and has one minimum per cycle.
//  2. Minima closer than T0 / 2 to a lower one are dropped (ripple, not cycles).
//  3. The GCI sits at a fixed phase of y's cycle, which depends on the vocal tract and on the
//     recording's polarity. SEDREAMS takes it from a histogram of hand-marked GCIs; here it is
//     measured on the utterance itself: the circular mean phase phi, over the voiced cycles
//     between consecutive minima a < b, of the strongest residual peak's position (q - a) /
//     (b - a). Each minimum m then expects its GCI at c = m + phi T0(m), and the GCI is the
//     strongest residual peak in [(c_prev + c) / 2, (c + c_next) / 2): the intervals tile the
//     signal, centred where GCIs are, so no cycle is searched twice or missed.
//  4. Only peaks in voiced frames are kept, and of two GCIs closer than T0 / 2 the weaker goes.
//
// "Strongest peak" is the most negative residual sample under negative polarity: the glottal
// closure is the negative spike of the glottal flow derivative in speech of positive polarity
// (pressure up = positive). ResidualPolarity::automatic takes the sign of the residual's
// skewness over voiced samples instead (negative skew: negative peaks), since recordings are
// often inverted.
//
// Frames follow the F0 track's convention: frame i is centred on sample i * frame_period, and
// sample n belongs to frame round(n / frame_period); frames past the end of the track count as
// unvoiced.

#include <cstddef>
#include <span>
#include <vector>

namespace lasyn {

enum class ResidualPolarity { automatic, negative, positive };

struct GciOptions {
  double window_periods = 1.75;  // Blackman length of the mean-based signal, in T0; in [1, 3]
  ResidualPolarity polarity = ResidualPolarity::automatic;
};

// Sorted sample positions of the GCIs of `speech`, given its prediction residual (aligned at
// sample 0, as mlsa_inverse_filtering gives it; only the first min(speech, residual) samples
// are searched) and its F0 track (Hz, 0 = unvoiced) of frames `frame_period` samples apart.
// Throws Error on a sample rate below 1000 Hz, a frame period below one sample, options out of
// range, non-finite samples or F0, or a voiced F0 outside [20 Hz, sample_rate / 4].
std::vector<std::size_t> detect_glottal_closures(std::span<const double> speech,
                                                 std::span<const double> residual,
                                                 double sample_rate, std::span<const double> f0,
                                                 double frame_period,
                                                 const GciOptions& options = {});
std::vector<std::size_t> detect_glottal_closures(std::span<const float> speech,
                                                 std::span<const double> residual,
                                                 double sample_rate, std::span<const double> f0,
                                                 double frame_period,
                                                 const GciOptions& options = {});

}  // namespace lasyn
