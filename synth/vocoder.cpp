#include "synth/vocoder.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "synth/dsm_excitation.hpp"
#include "synth/mlsa_filter.hpp"
#include "synth/pulse_noise_excitation.hpp"

namespace lasyn {

const char* excitation_name(Excitation excitation) {
  return excitation == Excitation::Pulse ? "pulse" : "dsm";
}

std::vector<std::vector<double>> mlsa_frames(const Eigen::MatrixXd& mel_cepstra) {
  if (mel_cepstra.rows() == 0) throw Error("mlsa_frames", "no mel-cepstral frames");
  std::vector<std::vector<double>> frames(static_cast<std::size_t>(mel_cepstra.rows()) + 1);
  for (Eigen::Index t = 0; t < mel_cepstra.rows(); ++t)
    frames[std::size_t(t)].assign(mel_cepstra.row(t).begin(), mel_cepstra.row(t).end());
  frames.back() = frames[frames.size() - 2];
  return frames;
}

std::vector<double> vocode(const Eigen::MatrixXd& mel_cepstra, std::span<const double> f0,
                           const VocoderOptions& options, std::span<const double> eigenresidual) {
  if (mel_cepstra.rows() == 0 || mel_cepstra.cols() == 0)
    throw Error("vocode", "no mel-cepstral frames");
  if (static_cast<std::size_t>(mel_cepstra.rows()) != f0.size())
    throw Error("vocode", fmt::format("{} mel-cepstral frames but {} F0 values", mel_cepstra.rows(),
                                      f0.size()));
  const ExcitationOptions excitation{options.sample_rate, options.frame_period, options.seed};
  const std::vector<double> source =
      options.excitation == Excitation::Pulse
          ? pulse_noise_excitation(f0, excitation)
          : dsm_excitation(f0, eigenresidual, excitation, options.max_voiced_frequency);
  MlsaSynthesisOptions filter;
  filter.frame_period = options.frame_period;
  return mlsa_synthesis(source, mlsa_frames(mel_cepstra), options.alpha, filter);
}

}  // namespace lasyn
