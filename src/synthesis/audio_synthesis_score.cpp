#include "synthesis/audio_synthesis_score.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "synth/observation_layout.hpp"

namespace lasyn {

namespace {

// Calls visit(first, end, label) for the frames [first, end) of each label.
template <typename Visit>
void for_each_segment(std::size_t frames, const std::vector<int>& starts,
                      const std::vector<Label>& labels, Visit visit) {
  if (starts.size() != labels.size())
    throw Error(
        fmt::format("audio scores: {} label starts for {} labels", starts.size(), labels.size()));
  for (std::size_t l = 0; l < labels.size(); ++l) {
    const auto first = static_cast<std::size_t>(starts[l]);
    const std::size_t end =
        l + 1 < labels.size() ? static_cast<std::size_t>(starts[l + 1]) : frames;
    visit(std::min(first, frames), std::min(end, frames), labels[l]);
  }
}

}  // namespace

void PhoneBaseline::add(const AudioTrack& track, const std::vector<int>& label_starts,
                        const std::vector<Label>& labels) {
  if (track.f0.size() != std::size_t(track.mel_cepstrum.rows()) ||
      (!sums_.empty() && sums_.begin()->second.mel_cepstrum.size() != track.mel_cepstrum.cols()))
    throw Error(
        "phone baseline: a track whose F0 and mel-cepstra disagree with each other or "
        "with the tracks before");
  for_each_segment(track.f0.size(), label_starts, labels,
                   [&](std::size_t first, std::size_t end, const Label& label) {
                     if (first >= end) return;  // a label that rounds to no frame
                     Sums& s = sums_[label.name];
                     if (s.mel_cepstrum.size() == 0)
                       s.mel_cepstrum = Eigen::VectorXd::Zero(track.mel_cepstrum.cols());
                     for (std::size_t t = first; t < end; ++t) {
                       s.mel_cepstrum += track.mel_cepstrum.row(Eigen::Index(t)).transpose();
                       ++s.frames;
                       if (track.f0[t] > 0) {
                         s.log_f0 += std::log(track.f0[t]);
                         ++s.voiced;
                       }
                     }
                   });
}

PhoneMean PhoneBaseline::mean(const std::string& phone) const {
  if (sums_.empty()) throw Error("phone baseline: no training frames");
  const auto it = sums_.find(phone);
  Sums s;
  if (it != sums_.end()) {
    s = it->second;
  } else {
    s = sums_.begin()->second;
    for (auto other = std::next(sums_.begin()); other != sums_.end(); ++other) {
      s.mel_cepstrum += other->second.mel_cepstrum;
      s.log_f0 += other->second.log_f0;
      s.frames += other->second.frames;
      s.voiced += other->second.voiced;
    }
  }
  PhoneMean m;
  m.mel_cepstrum = s.mel_cepstrum / double(s.frames);
  if (2 * s.voiced > s.frames) m.f0 = std::exp(s.log_f0 / double(s.voiced));
  return m;
}

AudioTrack PhoneBaseline::predict(std::size_t frames, const std::vector<int>& label_starts,
                                  const std::vector<Label>& labels) const {
  AudioTrack track;
  track.f0.assign(frames, 0.0);
  for_each_segment(
      frames, label_starts, labels, [&](std::size_t first, std::size_t end, const Label& label) {
        const PhoneMean m = mean(label.name);
        if (track.mel_cepstrum.size() == 0)
          track.mel_cepstrum = Eigen::MatrixXd::Zero(Eigen::Index(frames), m.mel_cepstrum.size());
        for (std::size_t t = first; t < end; ++t) {
          track.mel_cepstrum.row(Eigen::Index(t)) = m.mel_cepstrum.transpose();
          track.f0[t] = m.f0;
        }
      });
  return track;
}

std::vector<bool> laughter_frames(std::size_t frames, const std::vector<int>& label_starts,
                                  const std::vector<Label>& labels, const VoiceData& data) {
  std::vector<bool> mask(frames, false);
  for_each_segment(frames, label_starts, labels,
                   [&](std::size_t first, std::size_t end, const Label& label) {
                     if (data.context.pause_units.count(label.name)) return;
                     for (std::size_t t = first; t < end; ++t) mask[t] = true;
                   });
  return mask;
}

AudioDistortion audio_distortion(const AudioTrack& original, const AudioTrack& synthesized,
                                 const std::vector<bool>& mask) {
  AudioDistortion d;
  d.add_mel_cepstra(original.mel_cepstrum, synthesized.mel_cepstrum, mask);
  d.add_f0(original.f0, synthesized.f0, mask);
  return d;
}

}  // namespace lasyn
