#pragma once

// The report's stimuli section, from STIMULI/manifest.json: one row per laugh with a
// thumbnail of each condition's video (its middle frame, at most kThumbnailWidth pixels wide,
// as an inline PNG) linked to the video, the durations, sizes and shortened hashes, links to
// the laugh's comparison grid when one was made, and the laughs left out with their reasons.
#include <string>
#include <vector>

#include "formats/work_layout.hpp"
#include "render/film/frame_buffers.hpp"

namespace lasyn {

inline constexpr int kThumbnailWidth = 96;

// `image` shrunk to `width` pixels wide (box filter; never enlarged), keeping its aspect.
Image8 thumbnail(const Image8& image, int width);

struct StimuliSection {
  std::string html;
  std::vector<std::string> laughs;  // the eligible laughs, in the table's order
  std::size_t thumbnails = 0;
};

// Links are relative to the layout's run directory (the report sits in it). Throws Error naming
// manifest.json when it is missing or malformed, or a listed video that cannot be read.
StimuliSection stimuli_section(const WorkLayout& layout);

}  // namespace lasyn
