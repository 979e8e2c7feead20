#include "formats/stimulus_record.hpp"

#include <cmath>

#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {

nlohmann::json stimulus_record_json(const StimulusRecord& r) {
  nlohmann::json json{{"condition", r.condition},
                      {"utterance", r.utterance},
                      {"file", r.file},
                      {"motion", r.motion},
                      {"audio", r.audio},
                      {"motion_source", r.motion_source},
                      {"audio_source", r.audio_source},
                      {"recipe", r.recipe},
                      {"sha256", r.sha256},
                      {"bytes", r.bytes},
                      {"seconds", r.seconds},
                      {"frames", r.frames},
                      {"width", r.width},
                      {"height", r.height},
                      {"spp", r.spp},
                      {"fps", r.fps},
                      {"scene", r.scene},
                      {"lasyn_version", r.lasyn_version}};
  for (const auto& [key, value] : {std::pair{"visual_voice", &r.visual_voice},
                                   {"audio_voice", &r.audio_voice},
                                   {"visual_model", &r.visual_model}}) {
    if (!value->empty()) json[key] = *value;
  }
  return json;
}

namespace {

std::string optional_text(const JsonNode& root, const char* key) {
  const std::optional<JsonNode> node = root.find(key);
  if (!node) return {};
  return node->text();
}

std::string provenance(const JsonNode& root, const char* key) {
  const std::string text = root[key].text();
  if (text != "original" && text != "synthesized")
    root[key].fail("expected \"original\" or \"synthesized\", found \"" + text + "\"");
  return text;
}

}  // namespace

StimulusRecord parse_stimulus_record(std::string_view text, const std::string& file) {
  const nlohmann::json document = parse_json_document(text, file);
  return read_stimulus_record(JsonNode(document, "", file, "a stimulus record"));
}

StimulusRecord read_stimulus_record(const JsonNode& root) {
  root.only({"condition",    "utterance",   "file",        "motion", "audio",   "motion_source",
             "audio_source", "recipe",      "sha256",      "bytes",  "seconds", "frames",
             "width",        "height",      "spp",         "fps",    "scene",   "lasyn_version",
             "visual_voice", "audio_voice", "visual_model"});
  StimulusRecord r;
  r.condition = root["condition"].text();
  r.utterance = root["utterance"].text();
  r.file = root["file"].text();
  r.motion = provenance(root, "motion");
  r.audio = provenance(root, "audio");
  r.motion_source = root["motion_source"].text();
  r.audio_source = root["audio_source"].text();
  r.recipe = root["recipe"].text();
  r.sha256 = root["sha256"].text();
  const double bytes = root["bytes"].number();
  if (bytes < 0 || bytes != std::floor(bytes) || bytes > 9.0e15)
    root["bytes"].fail("expected a whole number of bytes");
  r.bytes = static_cast<std::uint64_t>(bytes);
  r.seconds = root["seconds"].number();
  r.frames = root["frames"].integer(0, 100000000);
  r.width = root["width"].integer(2, 16384);
  r.height = root["height"].integer(2, 16384);
  r.spp = root["spp"].integer(1, 1 << 20);
  r.fps = root["fps"].positive();
  r.scene = root["scene"].text();
  r.lasyn_version = root["lasyn_version"].text();
  r.visual_voice = optional_text(root, "visual_voice");
  r.audio_voice = optional_text(root, "audio_voice");
  r.visual_model = optional_text(root, "visual_model");
  return r;
}

}  // namespace lasyn
