#pragma once

// Sample-rate conversion of a mono track with libswresample, for the AAC encoder, which takes
// 48 kHz here: the rate of video production, and one that every player supports.
//
// Alignment: output sample j is the band-limited input at time j / rate (no delay added by the
// filter: its buffered tail is flushed and the output cut to exactly
// round(n * rate / input_rate) samples), so the track keeps its duration and its timing to
// within a sample; the video's audio-picture sync rests on that.
#include <vector>

#include "formats/audio_file.hpp"

namespace lasyn {

// Throws Error for an input rate that is not a positive whole number of Hz, no samples, or NaN
// or infinite samples. The same rate returns the samples unchanged.
std::vector<float> resample_mono(const Audio& audio, int rate);

}  // namespace lasyn
