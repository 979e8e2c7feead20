#pragma once

// lasyn study init: a new study database from a stimuli manifest and a design.
#include <cstddef>
#include <filesystem>
#include <string>

#include "study/study_design.hpp"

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

std::string format_study_init_summary(const StudyInitResult& result);

}  // namespace lasyn
