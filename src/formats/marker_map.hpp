#pragma once

// Marker maps: how the markers of a raw motion-capture file (C3D, TRC, marker BVH), named as
// the capture system named them, become lasyn's markers. A JSON file:
//
//   {"format": "lasyn-marker-map",
//    "markers": {"Face:LeftMouthCorner": "MOUTH_CORNER_L", ..., "HeadRig:Top": "rigid",
//                "Body:Chest": "drop", "Face:Extra1": "keep"}}
//
// Each file marker gets one role: one of the template markers (each at most once, at least
// kMinTemplateMarkers of them: the avatar is bound to the corpus through them), "rigid" (rigid
// with the skull: it helps fit the head pose), "drop", or "keep" (carried into the corpus under
// its own name: prepare, train and synth model it with the rest, and the avatar is bound to it
// by its neutral position). The template's names are the caller's (face/marker_set.hpp), so that
// this parser stays below the face library.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

enum class MarkerRole { Template, Rigid, Drop, Keep };

inline constexpr int kMinTemplateMarkers = 4;

struct MarkerMapping {
  std::string file_name;  // as the capture file names the marker
  MarkerRole role = MarkerRole::Drop;
  int template_index = -1;  // into the template names, for MarkerRole::Template only
};

struct MarkerMap {
  std::vector<MarkerMapping> markers;  // sorted by file_name
};

inline constexpr std::string_view kMarkerMapFormat = "lasyn-marker-map";

// Throws Error naming `file` and the JSON pointer of the field at fault: a role that is neither
// a template name nor rigid/drop/keep, a template name given twice, fewer than kMinTemplateMarkers
// template names, an empty marker name, unknown fields.
MarkerMap parse_marker_map(std::string_view text, const std::string& file,
                           const std::vector<std::string_view>& template_names);
MarkerMap read_marker_map(const std::filesystem::path& path,
                          const std::vector<std::string_view>& template_names);

// The map as parse_marker_map reads it back.
std::string format_marker_map(const MarkerMap& map,
                              const std::vector<std::string_view>& template_names);

}  // namespace lasyn
