#include "synthesis/synthesis_selection.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/files.hpp"
#include "formats/voice_summary_file.hpp"

namespace lasyn {

namespace fs = std::filesystem;

std::map<std::string, std::string> voice_split(const VoiceFiles& voice) {
  const VoiceTrainingSummary summary = read_voice_summary(voice.summary());
  std::map<std::string, std::string> split;
  for (const std::string& name : summary.training) split[name] = "train";
  for (const std::string& name : summary.held_out) split[name] = "held-out";
  return split;
}

std::string utterance_set(const std::map<std::string, std::string>& split,
                          const std::string& name) {
  const auto it = split.find(name);
  return it == split.end() ? "untrainable" : it->second;
}

std::vector<std::size_t> chosen_utterances(const VoiceData& data,
                                           const std::vector<std::string>& names) {
  std::vector<std::size_t> out;
  if (names.empty()) {
    for (std::size_t u = 0; u < data.names.size(); ++u) out.push_back(u);
    return out;
  }
  for (const std::string& name : names) {
    const auto it = std::lower_bound(data.names.begin(), data.names.end(), name);
    if (it == data.names.end() || *it != name)
      throw Error(data.files.labels().string() + ": no transcription of utterance '" + name + "'");
    out.push_back(static_cast<std::size_t>(it - data.names.begin()));
  }
  return out;
}

}  // namespace lasyn
