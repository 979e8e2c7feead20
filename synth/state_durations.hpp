#pragma once

// State durations (frames per HMM state) the way hts_engine API 1.10 chooses them
// (HTS_sstream.c, HTS_label.c). Each model (a phone or laughter segment) has one Gaussian
// duration per emitting state: mean and variance in frames.
//
// Rounding is hts_engine's throughout: a value x becomes floor(x + 0.5), and never less than 1.

#include <cstdint>
#include <optional>
#include <vector>

namespace lasyn {

// One model's state duration distributions, and, when the label fixed it, where the model ends:
// a fractional frame index counted from the start of the utterance (see label_time_to_frame).
struct ModelDurations {
  std::vector<double> means;      // one per state, frames
  std::vector<double> variances;  // one per state, frames^2
  std::optional<double> end_frame;
};

// HTS_set_default_duration: each state gets its rounded mean (at least one frame).
std::vector<int> default_state_durations(const std::vector<double>& means);

// HTS_set_specified_duration: shares `frames` (rounded) over the states. With
// rho = (frames - sum of means) / (sum of variances), state i gets mean_i + rho * variance_i,
// rounded; while the rounded total differs from the target, one frame is added to (or removed
// from, keeping every state at >= 1 frame) the state whose (duration -/+ 1 - mean) / variance
// stays closest to rho, the first such state on ties. The total is then exactly the target.
// A target of fewer frames than states throws Error (hts_engine only warns and gives one frame
// per state). When every variance is 0 the surplus is shared as if they were all 1, where
// hts_engine would divide by zero. Negative or non-finite inputs throw Error.
std::vector<int> specified_state_durations(const std::vector<double>& means,
                                           const std::vector<double>& variances, double frames);

// HTS_Label_load: a label time in 100 ns units as a fractional frame index,
// time * sampling_rate / (frame_period * 1e7), frame_period in samples (hts_engine -p).
double label_time_to_frame(double time_100ns, int sampling_rate, int frame_period_samples);

// One label line's times in 100 ns units; either may be missing.
struct LabelTimes {
  std::optional<std::int64_t> start;
  std::optional<std::int64_t> end;
};

// HTS_Label_check_time then label_time_to_frame: the end frame of each label, where a missing
// end is taken from the next label's start (the first label's start is always 0).
std::vector<std::optional<double>> label_end_frames(const std::vector<LabelTimes>& labels,
                                                    int sampling_rate, int frame_period_samples);

// HTS_SStreamSet_create with phoneme alignment (hts_engine -vp): walks the models keeping the
// integer frame count already assigned; at each model with an end frame, the states since the
// previous such model (the models without end frames before it are merged into it) share
// end_frame - assigned frames with specified_state_durations. Since the target is measured from
// the frames actually assigned, rounding never accumulates: every model with an end frame ends
// at floor(end_frame + 0.5). States after the last end frame take default_state_durations (as
// hts_engine does after warning). Returns one duration per state, models in order.
std::vector<int> aligned_state_durations(const std::vector<ModelDurations>& models);

// HTS_SStreamSet_create without alignment: default durations at speed 1; otherwise all states
// of the utterance share (sum of all means) / speed frames with specified_state_durations.
std::vector<int> unaligned_state_durations(const std::vector<ModelDurations>& models,
                                           double speed = 1.0);

}  // namespace lasyn
