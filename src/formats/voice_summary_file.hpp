#pragma once

// WORK/<modality>/voice/summary.json: what `lasyn train` did (train/voice_training.hpp): the
// split into training and held-out utterances, the questions and trees, the log-likelihood of
// every training stage, and for audio the eigenresidual's fit. `lasyn synth` reads the split
// from it, the run report the rest. NaN is written as null.
#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

struct VoiceUnitSummary {
  std::string unit;
  int segments = 0, frames = 0;
  std::vector<double> log_likelihood;  // segmental k-means, per iteration
};

struct VoiceStageSummary {
  std::string name;
  std::vector<double> log_likelihood;  // per frame, per EM iteration
};

struct VoiceTrainingSummary {
  std::vector<std::string> training, held_out, untrainable, failed;
  std::size_t training_frames = 0;
  struct Eigenresidual {
    std::size_t frames = 0, glottal_closures = 0;
    double explained_variance = 0;
  };
  std::optional<Eigenresidual> eigenresidual;  // audio only
  int questions = 0;
  bool default_questions = true;
  int full_contexts = 0;
  std::vector<VoiceUnitSummary> units;
  std::vector<VoiceStageSummary> stages;
  std::map<std::string, std::vector<std::size_t>> tree_leaves;  // stream -> per state
  std::size_t duration_tree_leaves = 0;
};

nlohmann::json voice_summary_json(const VoiceTrainingSummary& summary);
// The JSON, indented by two, atomically.
void write_voice_summary(const std::filesystem::path& path, const VoiceTrainingSummary& summary);
// Errors name `file` and the field.
VoiceTrainingSummary parse_voice_summary(std::string_view text, const std::string& file);
VoiceTrainingSummary read_voice_summary(const std::filesystem::path& path);

}  // namespace lasyn
