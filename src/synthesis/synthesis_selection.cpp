#include "synthesis/synthesis_selection.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/files.hpp"
#include "formats/json_document.hpp"

namespace lasyn {

namespace fs = std::filesystem;

std::map<std::string, std::string> voice_split(const fs::path& voice_dir) {
  const fs::path file = voice_dir / "summary.json";
  const nlohmann::json j = parse_json_document(read_file(file), file.string());
  std::map<std::string, std::string> split;
  for (const char* set : {"training", "held_out"}) {
    if (!j.contains(set) || !j[set].is_array())
      throw Error(file.string() + ": no " + set + " list");
    for (const auto& name : j[set]) {
      if (!name.is_string()) throw Error(file.string() + ": " + set + ": not a name");
      split[name.get<std::string>()] = set == std::string("training") ? "train" : "held-out";
    }
  }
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
      throw Error((data.dir / "lab").string() + ": no transcription of utterance '" + name + "'");
    out.push_back(static_cast<std::size_t>(it - data.names.begin()));
  }
  return out;
}

}  // namespace lasyn
