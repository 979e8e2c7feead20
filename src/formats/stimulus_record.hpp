#pragma once

// What made one stimulus video: STIM/records/Ck/NAME.json, written when the video is in place.
// A batch rerun with the same arguments redoes a video unless its record's recipe (a hash of
// everything that decides the video's bytes: sources, neutral face, scene and render settings,
// lasyn's version) is the one it would use now and the file still has the recorded size and
// SHA-256; the manifest is assembled from these records.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "formats/json_node.hpp"

namespace lasyn {

struct StimulusRecord {
  std::string condition, utterance;
  std::string file;                         // relative to the stimuli directory
  std::string motion, audio;                // "original" or "synthesized"
  std::string motion_source, audio_source;  // the files they came from
  std::string recipe;                       // SHA-256 of what decides the bytes
  std::string sha256;                       // of the video file
  std::uint64_t bytes = 0;
  double seconds = 0;  // the video's duration
  int frames = 0, width = 0, height = 0, spp = 0;
  double fps = 0;
  std::string scene;  // the scene file, or "built-in"
  std::string lasyn_version;
  // SHA-256 prefixes (16 hex digits) of the voices behind the synthesized tracks, and of the
  // visual model whose neutral face every render starts from; empty when the work directory
  // does not hold them (tracks synthesized elsewhere).
  std::string visual_voice, audio_voice, visual_model;
};

nlohmann::json stimulus_record_json(const StimulusRecord& record);
// Throws Error naming the file and the field.
StimulusRecord parse_stimulus_record(std::string_view text, const std::string& file);
// One record inside a larger document (the stimuli's manifest).
StimulusRecord read_stimulus_record(const JsonNode& node);

}  // namespace lasyn
