#include "formats/stimulus_manifest.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/csv_field.hpp"
#include "core/files.hpp"
#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {
namespace {

bool synthesized(const JsonNode& node) {
  const std::string text = node.text();
  if (text != "original" && text != "synthesized")
    node.fail("expected \"original\" or \"synthesized\", found \"" + text + "\"");
  return text == "synthesized";
}

ManifestCondition read_condition(const JsonNode& node) {
  node.only({"name", "motion", "audio"});
  return {node["name"].text(), synthesized(node["motion"]), synthesized(node["audio"])};
}

LeftOutUtterance read_left_out(const JsonNode& node) {
  node.only({"utterance", "reason"});
  return {node["utterance"].text(), node["reason"].text()};
}

}  // namespace

std::string stimulus_manifest_json(const StimulusManifest& m) {
  nlohmann::json left_out = nlohmann::json::array();
  for (const LeftOutUtterance& u : m.left_out)
    left_out.push_back({{"utterance", u.name}, {"reason", u.reason}});
  nlohmann::json videos = nlohmann::json::array();
  for (const StimulusRecord& record : m.videos) videos.push_back(stimulus_record_json(record));
  nlohmann::json conditions = nlohmann::json::array();
  for (const ManifestCondition& c : m.conditions)
    conditions.push_back({{"name", c.name},
                          {"motion", c.synthesized_motion ? "synthesized" : "original"},
                          {"audio", c.synthesized_audio ? "synthesized" : "original"}});
  const nlohmann::json manifest{{"corpus", m.corpus},         {"work", m.work},
                                {"scene", m.scene},           {"conditions", conditions},
                                {"utterances", m.utterances}, {"eligible", m.eligible},
                                {"videos", m.videos.size()},  {"left_out", left_out},
                                {"stimuli", videos}};
  return manifest.dump(2) + "\n";
}

std::string stimulus_manifest_csv(const StimulusManifest& m) {
  std::string csv =
      "condition,utterance,file,motion,audio,seconds,frames,width,height,fps,spp,bytes,sha256,"
      "recipe,motion_source,audio_source,scene,lasyn_version,visual_voice,audio_voice,"
      "visual_model\n";
  for (const StimulusRecord& r : m.videos) {
    csv += fmt::format("{},{},{},{},{},{:.6f},{},{},{},{:.6g},{},{},{},{},{},{},{},{},{},{},{}\n",
                       r.condition, csv_field(r.utterance), csv_field(r.file), r.motion, r.audio,
                       r.seconds, r.frames, r.width, r.height, r.fps, r.spp, r.bytes, r.sha256,
                       r.recipe, csv_field(r.motion_source), csv_field(r.audio_source),
                       csv_field(r.scene), r.lasyn_version, r.visual_voice, r.audio_voice,
                       r.visual_model);
  }
  return csv;
}

void write_stimulus_manifest(const std::filesystem::path& dir, const StimulusManifest& m) {
  write_file(dir / "manifest.json", stimulus_manifest_json(m));
  write_file(dir / "manifest.csv", stimulus_manifest_csv(m));
}

StimulusManifest parse_stimulus_manifest(std::string_view text, const std::string& file) {
  const nlohmann::json document = parse_json_document(text, file);
  const JsonNode root(document, "", file, "a stimulus manifest");
  root.only({"corpus", "work", "scene", "conditions", "utterances", "eligible", "videos",
             "left_out", "stimuli"});
  StimulusManifest m;
  m.corpus = root["corpus"].string();
  m.work = root["work"].string();
  m.scene = root["scene"].string();
  for (const JsonNode& c : root["conditions"].elements(-1, ""))
    m.conditions.push_back(read_condition(c));
  m.utterances = root["utterances"].count();
  m.eligible = root["eligible"].count();
  for (const JsonNode& u : root["left_out"].elements(-1, ""))
    m.left_out.push_back(read_left_out(u));
  const JsonNode videos = root["stimuli"];
  for (const JsonNode& v : videos.elements(-1, "")) m.videos.push_back(read_stimulus_record(v));
  if (root["videos"].count() != m.videos.size())
    root["videos"].fail(
        fmt::format("says {} videos, the list holds {}", root["videos"].count(), m.videos.size()));
  return m;
}

StimulusManifest read_stimulus_manifest(const std::filesystem::path& path) {
  return parse_stimulus_manifest(read_file(path), path.string());
}

}  // namespace lasyn
