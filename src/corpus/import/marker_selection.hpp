#pragma once

// Which of a raw file's markers become what: the template markers (in marker_set() order), the
// extra markers rigid with the skull, those kept for the report, and those dropped.
#include <optional>
#include <string>
#include <vector>

#include "formats/marker_map.hpp"

namespace lasyn {

struct MarkerSelection {
  std::vector<int> template_markers;  // per template marker, its file marker index or -1
  std::vector<int> rigid;             // file marker indices, file order
  std::vector<int> kept;              // file marker indices, in the order of their names
  std::vector<std::string> dropped;   // file names the map drops
  std::vector<std::string> unmapped;  // file names absent from the map, dropped too
};

// With a map, every marker it does not drop must be in the file; without one, the file
// must name every template marker itself (other names are unmapped). Throws Error naming `file`
// and the first marker that is missing.
MarkerSelection select_markers(const std::vector<std::string>& file_names,
                               const std::optional<MarkerMap>& map, const std::string& file);

// The template's marker names, for parse_marker_map.
std::vector<std::string_view> template_marker_names();

}  // namespace lasyn
