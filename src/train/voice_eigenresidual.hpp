#pragma once

// The DSM eigenresidual of an audio voice, learnt when the voice is trained from the recordings
// of its training utterances (WORK/audio/model.json says where the corpus is): each recording is
// inverse-filtered with its own analysed mel-cepstra (mlsa_inverse_filtering), its glottal
// closures found in that residual (detect_glottal_closures, with the analysed F0), and the
// pitch-synchronous frames around them give the eigenresidual (learn_eigenresidual). It is
// stored with the voice as WORK/audio/voice/eigenresidual.txt.

#include <cstddef>
#include <vector>

#include "formats/audio_model.hpp"
#include "synth/eigenresidual.hpp"
#include "train/voice_data.hpp"

namespace lasyn {

// `utterances` index data.names. Throws Error naming the recording for an unreadable one or
// one whose length disagrees with its observation file.
EigenresidualFit learn_voice_eigenresidual(const VoiceData& data, const AudioModel& model,
                                           const std::vector<std::size_t>& utterances,
                                           unsigned threads);

}  // namespace lasyn
