#include "train/audio_track.hpp"

#include <cmath>

namespace lasyn {

AudioTrack audio_track_from_observations(const Eigen::MatrixXd& frames,
                                         const ObservationLayout& layout) {
  AudioTrack track;
  track.mel_cepstrum = frames.leftCols(layout.streams[0].static_size);
  const int lf0 = layout.offset(1);
  for (Eigen::Index t = 0; t < frames.rows(); ++t)
    track.f0.push_back(frame_present(layout, 1, frames.row(t)) ? std::exp(frames(t, lf0)) : 0.0);
  return track;
}

}  // namespace lasyn
