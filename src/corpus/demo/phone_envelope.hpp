#pragma once

namespace lasyn {

// Loudness contours of laughter phones: the gain, peak 1, at `t` seconds into a phone lasting
// `duration` seconds, 0 outside it. Every contour starts and ends at zero with raised-cosine
// ramps of a few milliseconds, so that no phone clicks on or off.

// A voiced nucleus: a short attack, then the decay of a laugh syllable, which is loudest
// right after its onset.
double nucleus_envelope(double t, double duration);

// The /h/ that opens a syllable: breath swelling into the vowel, at full strength when the
// vowel starts. It carries on into the vowel for a moment (onset_tail), since the glottis
// takes time to close.
double onset_envelope(double t, double duration);
double onset_tail(double t);
constexpr double kOnsetTailSeconds = 0.025;

// A voiceless syllable: an /h/ of its own, with the shape of a nucleus but softer edges.
double voiceless_envelope(double t, double duration);

}  // namespace lasyn
