#include "formats/voice_summary_file.hpp"

#include "core/files.hpp"
#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {
namespace {

// "duration" sits among the streams' names in tree_leaves.
constexpr const char* kDurationTree = "duration";

VoiceUnitSummary read_unit(const JsonNode& node) {
  node.only({"unit", "segments", "frames", "log_likelihood"});
  return {node["unit"].text(), node["segments"].integer(), node["frames"].integer(),
          node["log_likelihood"].reals()};
}

VoiceStageSummary read_stage(const JsonNode& node) {
  node.only({"name", "log_likelihood"});
  return {node["name"].text(), node["log_likelihood"].reals()};
}

VoiceTrainingSummary::Eigenresidual read_eigenresidual(const JsonNode& node) {
  node.only({"frames", "glottal_closures", "explained_variance"});
  return {node["frames"].count(), node["glottal_closures"].count(),
          node["explained_variance"].real()};
}

void read_trees(const JsonNode& node, VoiceTrainingSummary& s) {
  for (const auto& [name, leaves] : node.members()) {
    if (name == kDurationTree) {
      s.duration_tree_leaves = leaves.count();
      continue;
    }
    for (const JsonNode& state : leaves.elements(-1, ""))
      s.tree_leaves[name].push_back(state.count());
  }
}

// The arrays of a list, none when the writer left it out (it does so when it is empty).
template <typename T, typename Read>
std::vector<T> optional_list(const JsonNode& root, const char* key, Read read) {
  std::vector<T> list;
  if (const auto node = root.find(key))
    for (const JsonNode& element : node->elements(-1, "")) list.push_back(read(element));
  return list;
}

}  // namespace

nlohmann::json voice_summary_json(const VoiceTrainingSummary& s) {
  nlohmann::json j;
  j["training"] = s.training;
  j["held_out"] = s.held_out;
  j["untrainable"] = s.untrainable;
  j["training_frames"] = s.training_frames;
  if (const auto& e = s.eigenresidual)
    j["eigenresidual"] = {{"frames", e->frames},
                          {"glottal_closures", e->glottal_closures},
                          {"explained_variance", e->explained_variance}};
  j["questions"] = s.questions;
  j["default_questions"] = s.default_questions;
  j["full_contexts"] = s.full_contexts;
  for (const VoiceUnitSummary& u : s.units)
    j["units"].push_back({{"unit", u.unit},
                          {"segments", u.segments},
                          {"frames", u.frames},
                          {"log_likelihood", u.log_likelihood}});
  for (const VoiceStageSummary& stage : s.stages)
    j["stages"].push_back({{"name", stage.name}, {"log_likelihood", stage.log_likelihood}});
  for (const auto& [stream, leaves] : s.tree_leaves) j["tree_leaves"][stream] = leaves;
  j["tree_leaves"][kDurationTree] = s.duration_tree_leaves;
  j["failed"] = s.failed;
  return j;
}

void write_voice_summary(const std::filesystem::path& path, const VoiceTrainingSummary& summary) {
  write_file(path, voice_summary_json(summary).dump(2) + "\n");
}

VoiceTrainingSummary parse_voice_summary(std::string_view text, const std::string& file) {
  const nlohmann::json document = parse_json_document(text, file);
  const JsonNode root(document, "", file, "a voice summary");
  root.only({"training", "held_out", "untrainable", "training_frames", "eigenresidual", "questions",
             "default_questions", "full_contexts", "units", "stages", "tree_leaves", "failed"});
  VoiceTrainingSummary s;
  s.training = root["training"].strings();
  s.held_out = root["held_out"].strings();
  s.untrainable = root["untrainable"].strings();
  s.failed = root["failed"].strings();
  s.training_frames = root["training_frames"].count();
  if (const auto e = root.find("eigenresidual")) s.eigenresidual = read_eigenresidual(*e);
  s.questions = root["questions"].integer();
  s.default_questions = root["default_questions"].boolean();
  s.full_contexts = root["full_contexts"].integer();
  s.units = optional_list<VoiceUnitSummary>(root, "units", read_unit);
  s.stages = optional_list<VoiceStageSummary>(root, "stages", read_stage);
  read_trees(root["tree_leaves"], s);
  return s;
}

VoiceTrainingSummary read_voice_summary(const std::filesystem::path& path) {
  return parse_voice_summary(read_file(path), path.string());
}

}  // namespace lasyn
