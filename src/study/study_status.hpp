#pragma once

// lasyn study status: how far a study has come, for the researcher watching it run.
#include <filesystem>
#include <string>

#include "study/study_store.hpp"

namespace lasyn {

// A few lines: participants started, finished, active and abandoned (unseen for longer than
// the design's timeout), rated videos per condition, the least- and most-rated videos.
std::string study_status(const std::filesystem::path& study_dir,
                         double now = system_clock_seconds());

}  // namespace lasyn
