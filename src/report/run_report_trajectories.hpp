#pragma once

// The report's example trajectories: for a laugh, how far the lips open and how the head
// pitches over time, in the original capture (corpus BVH) and in its synthesized motion (the
// same duration, forced by the original's transcription), drawn together as inline SVG.
#include <filesystem>
#include <string>
#include <vector>

#include "formats/work_layout.hpp"

namespace lasyn {

// The HTML of the figures for `utterances`: two SVG plots per laugh, read from the layout's
// corpus (the BVH corpus.json names) and SYNTH_VISUAL/NAME.bvh. `id_prefix` keeps the figures'
// ids unique in the page. Throws Error naming a BVH that is missing or unreadable.
std::string trajectory_figures(const WorkLayout& layout, const std::vector<std::string>& utterances,
                               const std::string& id_prefix);

}  // namespace lasyn
