#pragma once

// How close synthesized laughter comes to the original recording, frame by frame (forced
// durations give both the same 5 ms frames), next to a baseline that knows only which phone
// each frame belongs to: each phone's mean mel-cepstrum, mean log F0 and majority voicing over
// the training utterances. Frames of pause units (silence) are left out: the measures are of
// the laughter, not of the room noise between bouts.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "formats/htk_label.hpp"
#include "synth/audio_distortion.hpp"
#include "train/audio_track.hpp"
#include "train/voice_data.hpp"

namespace lasyn {

struct PhoneMean {
  Eigen::VectorXd mel_cepstrum;
  double f0 = 0;  // Hz, exp of the mean log F0 of its voiced frames; 0 if mostly unvoiced
};

class PhoneBaseline {
 public:
  // Adds one training utterance's frames to its phones' sums.
  void add(const AudioTrack& track, const std::vector<int>& label_starts,
           const std::vector<Label>& labels);
  // Frame by frame: the mean of each frame's phone; a phone no training utterance has gets the
  // mean of all training frames. Throws Error if nothing was added.
  AudioTrack predict(std::size_t frames, const std::vector<int>& label_starts,
                     const std::vector<Label>& labels) const;

 private:
  struct Sums {
    Eigen::VectorXd mel_cepstrum;
    double log_f0 = 0;
    std::size_t frames = 0, voiced = 0;
  };
  PhoneMean mean(const std::string& phone) const;
  std::map<std::string, Sums> sums_;
};

// mask[t]: frame t lies in a label that is not a pause unit.
std::vector<bool> laughter_frames(std::size_t frames, const std::vector<int>& label_starts,
                                  const std::vector<Label>& labels, const VoiceData& data);

// MCD, F0 RMSE and voicing error of `synthesized` against `original` over the masked frames.
AudioDistortion audio_distortion(const AudioTrack& original, const AudioTrack& synthesized,
                                 const std::vector<bool>& mask);

}  // namespace lasyn
