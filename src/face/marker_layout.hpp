#pragma once

// A corpus's own marker set: the names of its markers in column order, and each marker's rest
// position (the BVH OFFSET its joint carries). lasyn's 33-marker template (marker_set.hpp) is one
// such layout, the demo corpus's and the default; an imported corpus may carry fewer or more
// markers, under the template's names where its marker map gives them and its own elsewhere.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

struct MarkerLayout {
  std::vector<std::string> names;  // column order: marker i is columns 3i, 3i+1, 3i+2
  Eigen::Matrix3Xd rest;           // 3 x size(), head frame, cm

  int size() const { return static_cast<int>(names.size()); }
  Eigen::Index coordinates() const { return 3 * static_cast<Eigen::Index>(names.size()); }
  std::optional<int> find(std::string_view name) const;
  // Exactly the template's markers in the template's order.
  bool is_template() const;
};

// The template's 33 markers at their neutral positions.
const MarkerLayout& template_layout();

// A layout of `names` (distinct): a template name rests at the template's position, any other
// at its column of `rest` (3 x names.size()), so that the template's markers keep one rest
// pose whatever corpus they come from.
MarkerLayout marker_layout(std::vector<std::string> names, const Eigen::Matrix3Xd& rest);

}  // namespace lasyn
