#pragma once

#include <Eigen/Core>
#include <vector>

#include "synth/observation_layout.hpp"

namespace lasyn {

// The static features of an utterance: mel-cepstra (T x (order + 1)) and F0 in Hz (0 unvoiced).
struct AudioTrack {
  Eigen::MatrixXd mel_cepstrum;
  std::vector<double> f0;
};

// The statics of an observation file's frames laid out as audio_layout: MCP and exp(LF0).
AudioTrack audio_track_from_observations(const Eigen::MatrixXd& frames,
                                         const ObservationLayout& layout);

}  // namespace lasyn
