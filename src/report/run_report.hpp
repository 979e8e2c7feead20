#pragma once

#include "formats/work_layout.hpp"

namespace lasyn {

// The last step of `lasyn run`: OUT/report.html, one self-contained page (inline CSS, inline
// SVG figures, thumbnails as data: URIs, only relative links to the run's own videos) that
// opens offline and tells what the run did: stage timings, corpus statistics, the visual
// analysis (PCA curves, clustering against the ground truth), example trajectories, the
// objective scores and voice training, and the stimuli. It only reads the files the stages
// wrote, and is the same bytes for the same files (no clock, no paths of the machine).
// Missing optional inputs (grids, ground truth, a voice's curve) leave their place saying so;
// a missing required file throws Error naming it, and report.html is then left as it was.
void write_run_report(const WorkLayout& layout);

}  // namespace lasyn
