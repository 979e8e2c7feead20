#include "formats/marker_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/files.hpp"
#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {
namespace {

MarkerMapping parse_mapping(const std::string& name, const JsonNode& role_node,
                            const std::vector<std::string_view>& template_names) {
  if (name.empty()) role_node.fail("a marker name must not be empty");
  const std::string role = role_node.text();
  if (role == "rigid") return {name, MarkerRole::Rigid, -1};
  if (role == "drop") return {name, MarkerRole::Drop, -1};
  if (role == "keep") return {name, MarkerRole::Keep, -1};
  const auto it = std::find(template_names.begin(), template_names.end(), role);
  if (it == template_names.end()) {
    role_node.fail(
        fmt::format("\"{}\" is neither one of the {} template markers nor rigid, drop "
                    "or keep",
                    role, template_names.size()));
  }
  return {name, MarkerRole::Template, static_cast<int>(it - template_names.begin())};
}

// Each template marker at most once, and at least kMinTemplateMarkers of them: the avatar is
// bound to a corpus through the template markers it has.
void check_template_coverage(const MarkerMap& map, const JsonNode& markers,
                             const std::vector<std::string_view>& template_names) {
  std::vector<const MarkerMapping*> owner(template_names.size(), nullptr);
  for (const MarkerMapping& m : map.markers) {
    if (m.role != MarkerRole::Template) continue;
    const auto i = static_cast<std::size_t>(m.template_index);
    if (owner[i]) {
      markers[m.file_name.c_str()].fail(
          fmt::format("{} is already the role of \"{}\"", template_names[i], owner[i]->file_name));
    }
    owner[i] = &m;
  }
  const auto given = std::count(owner.begin(), owner.end(), nullptr);
  if (static_cast<int>(owner.size() - static_cast<std::size_t>(given)) < kMinTemplateMarkers) {
    markers.fail(
        fmt::format("{} markers map to template names; at least {} are needed, to place "
                    "the head and bind the avatar",
                    owner.size() - static_cast<std::size_t>(given), kMinTemplateMarkers));
  }
}

}  // namespace

MarkerMap parse_marker_map(std::string_view text, const std::string& file,
                           const std::vector<std::string_view>& template_names) {
  const nlohmann::json document = parse_json_document(text, file);
  const JsonNode root(document, "", file, "a marker map");
  root.only({"format", "markers"});
  if (root["format"].string() != kMarkerMapFormat)
    root["format"].fail(fmt::format("must be \"{}\"", kMarkerMapFormat));
  const JsonNode markers = root["markers"];
  MarkerMap map;
  for (const auto& [name, role] : markers.members())
    map.markers.push_back(parse_mapping(name, role, template_names));
  check_template_coverage(map, markers, template_names);
  return map;
}

MarkerMap read_marker_map(const std::filesystem::path& path,
                          const std::vector<std::string_view>& template_names) {
  return parse_marker_map(read_file(path), path.string(), template_names);
}

std::string format_marker_map(const MarkerMap& map,
                              const std::vector<std::string_view>& template_names) {
  nlohmann::json markers = nlohmann::json::object();
  for (const MarkerMapping& m : map.markers) {
    switch (m.role) {
      case MarkerRole::Template:
        markers[m.file_name] = std::string(template_names.at(m.template_index));
        break;
      case MarkerRole::Rigid: markers[m.file_name] = "rigid"; break;
      case MarkerRole::Drop: markers[m.file_name] = "drop"; break;
      case MarkerRole::Keep: markers[m.file_name] = "keep"; break;
    }
  }
  const nlohmann::json document = {{"format", kMarkerMapFormat}, {"markers", markers}};
  return document.dump(2) + "\n";
}

}  // namespace lasyn
