#pragma once

// Which utterances `lasyn synth` synthesizes, and which set each belonged to when its voice was
// trained (WORK/<modality>/voice/summary.json): shared by both modalities.

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "train/voice_data.hpp"

namespace lasyn {

// Utterance -> "train" / "held-out" from the voice's summary.json; the rest are untrainable.
std::map<std::string, std::string> voice_split(const VoiceFiles& voice);

// The set of one utterance under that split.
std::string utterance_set(const std::map<std::string, std::string>& split, const std::string& name);

// Indices into data.names of `names` (all of them when empty). Throws Error naming the
// transcription directory for a name without a transcription.
std::vector<std::size_t> chosen_utterances(const VoiceData& data,
                                           const std::vector<std::string>& names);

}  // namespace lasyn
