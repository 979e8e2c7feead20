#pragma once

// STIM/manifest.json and STIM/manifest.csv: one row per stimulus video (condition, utterance,
// file, duration, sizes, settings, model versions, SHA-256), assembled from the batch's
// records. The JSON also names the conditions and says which utterances were left out and
// why; the CSV holds the video rows alone, one header line and RFC 4180 fields, ready for R's
// read.csv or pandas.read_csv. `lasyn stimuli` writes them; the run report and the perception
// study read the JSON back.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "formats/stimulus_record.hpp"

namespace lasyn {

struct ManifestCondition {
  std::string name;  // "C1" .. "C4"
  bool synthesized_motion = false, synthesized_audio = false;
};

struct LeftOutUtterance {
  std::string name, reason;
};

struct StimulusManifest {
  std::string corpus, work, scene;
  std::vector<ManifestCondition> conditions;
  std::size_t utterances = 0, eligible = 0;  // in the corpus; laughs eligible as stimuli
  std::vector<LeftOutUtterance> left_out;
  std::vector<StimulusRecord> videos;  // laugh by laugh, conditions in order
};

std::string stimulus_manifest_json(const StimulusManifest& manifest);
std::string stimulus_manifest_csv(const StimulusManifest& manifest);
// Writes both into `dir`, each atomically.
void write_stimulus_manifest(const std::filesystem::path& dir, const StimulusManifest& manifest);
// The JSON. Errors name `file` and the field.
StimulusManifest parse_stimulus_manifest(std::string_view text, const std::string& file);
StimulusManifest read_stimulus_manifest(const std::filesystem::path& path);

}  // namespace lasyn
