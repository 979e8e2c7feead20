#pragma once

// STIM/manifest.json and STIM/manifest.csv: one row per stimulus video (condition, utterance,
// file, duration, sizes, settings, model versions, SHA-256), assembled from the batch's
// records. The JSON also says which utterances were left out and why; the CSV holds the video
// rows alone, one header line and plain columns, ready for R's read.csv or pandas.read_csv.
#include <filesystem>
#include <string>
#include <vector>

#include "formats/stimulus_record.hpp"
#include "stimuli/stimulus_conditions.hpp"
#include "stimuli/stimulus_plan.hpp"

namespace lasyn {

struct StimulusManifest {
  std::string corpus, work, scene;
  std::vector<StimulusCondition> conditions;
  StimulusPlan plan;
  std::vector<StimulusRecord> videos;  // laugh by laugh, conditions in order
};

std::string stimulus_manifest_json(const StimulusManifest& manifest);
std::string stimulus_manifest_csv(const StimulusManifest& manifest);
// Writes both into `dir`, each atomically.
void write_stimulus_manifest(const std::filesystem::path& dir, const StimulusManifest& manifest);

}  // namespace lasyn
