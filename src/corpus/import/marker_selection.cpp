#include "corpus/import/marker_selection.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"
#include "face/marker_set.hpp"

namespace lasyn {
namespace {

int file_index(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

MarkerSelection select_by_name(const std::vector<std::string>& names, const std::string& file) {
  MarkerSelection s;
  for (const MarkerInfo& m : marker_set()) {
    const int i = file_index(names, std::string(m.name));
    if (i < 0) {
      throw Error(file, fmt::format("no marker {} (without --markers the file must name lasyn's "
                                    "{} markers)",
                                    m.name, kMarkerCount));
    }
    s.template_markers.push_back(i);
  }
  for (const std::string& name : names)
    if (!marker_index(name)) s.unmapped.push_back(name);
  return s;
}

const MarkerMapping* mapping_of(const MarkerMap& map, const std::string& name) {
  const auto it = std::lower_bound(
      map.markers.begin(), map.markers.end(), name,
      [](const MarkerMapping& m, const std::string& n) { return m.file_name < n; });
  return it != map.markers.end() && it->file_name == name ? &*it : nullptr;
}

MarkerSelection select_by_map(const std::vector<std::string>& names, const MarkerMap& map,
                              const std::string& file) {
  MarkerSelection s;
  s.template_markers.assign(kMarkerCount, -1);
  for (const MarkerMapping& m : map.markers) {
    const bool needed = m.role != MarkerRole::Drop;
    if (needed && file_index(names, m.file_name) < 0)
      throw Error(file, fmt::format("no marker \"{}\", which the marker map maps", m.file_name));
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const MarkerMapping* m = mapping_of(map, names[i]);
    const int index = static_cast<int>(i);
    if (!m)
      s.unmapped.push_back(names[i]);
    else if (m->role == MarkerRole::Template)
      s.template_markers[m->template_index] = index;
    else if (m->role == MarkerRole::Rigid)
      s.rigid.push_back(index);
    else if (m->role == MarkerRole::Keep)
      s.kept.push_back(index);
    else
      s.dropped.push_back(names[i]);
  }
  // In the map's order, so that every file of a corpus carries them in one order.
  std::sort(s.kept.begin(), s.kept.end(), [&](int a, int b) {
    return names[static_cast<std::size_t>(a)] < names[static_cast<std::size_t>(b)];
  });
  return s;
}

}  // namespace

MarkerSelection select_markers(const std::vector<std::string>& file_names,
                               const std::optional<MarkerMap>& map, const std::string& file) {
  return map ? select_by_map(file_names, *map, file) : select_by_name(file_names, file);
}

std::vector<std::string_view> template_marker_names() {
  std::vector<std::string_view> names;
  for (const MarkerInfo& m : marker_set()) names.push_back(m.name);
  return names;
}

}  // namespace lasyn
