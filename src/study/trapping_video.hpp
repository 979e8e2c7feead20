#pragma once

// The study's trapping video (ITU-T P.808's "trapping question", as a video): a still picture
// that says, in large letters, which score to give to every question, and the same instruction
// read aloud, so that a participant who neither watches nor listens is found out. Written at
// the stimuli's size and rate, with lasyn's own text labels, encoder and muxer.
#include <filesystem>

#include "study/study_design.hpp"

namespace lasyn {

// Writes `file` for design.trapping.score (labelled as the first question's scale labels it).
// Returns its duration in seconds.
double write_trapping_video(const std::filesystem::path& file, const StudyDesign& design, int width,
                            int height, double fps);

}  // namespace lasyn
