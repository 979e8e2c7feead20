#pragma once

// lasyn study init: a new study database from a stimuli manifest and a design.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/stimulus_manifest.hpp"
#include "study/study_design.hpp"
#include "study/video_assignment.hpp"

namespace lasyn {

struct StudyInitOptions {
  std::filesystem::path stimuli;  // STIM, holding manifest.json and the videos
  std::filesystem::path study;    // STUDY, made here; must not hold a study yet
  StudyDesign design = default_study_design();
};

struct StudyInitResult {
  std::filesystem::path database;
  std::size_t videos = 0, laughs = 0, conditions = 0;
};

// Checks every video of the manifest against its size and SHA-256 (Error naming the first
// that differs or is missing) and the design against the stimuli (its training and gold
// videos exist, a participant's videos can be drawn), then writes STUDY/study.sqlite whole or
// not at all.
StudyInitResult init_study(const StudyInitOptions& options);

// The videos a participant's draw comes from: the stimuli that are neither the design's
// training nor its gold videos. Throws Error when the manifest lacks one of those.
std::vector<AssignableVideo> drawable_pool(const StimulusManifest& manifest,
                                           const StudyDesign& design);

std::string format_study_init_summary(const StudyInitResult& result);

}  // namespace lasyn
