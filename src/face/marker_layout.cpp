#include "face/marker_layout.hpp"

#include <algorithm>

#include "face/marker_set.hpp"

namespace lasyn {

std::optional<int> MarkerLayout::find(std::string_view name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<int>(it - names.begin());
}

bool MarkerLayout::is_template() const { return names == template_layout().names; }

const MarkerLayout& template_layout() {
  static const MarkerLayout layout = [] {
    MarkerLayout l;
    for (const MarkerInfo& m : marker_set()) l.names.emplace_back(m.name);
    const Eigen::VectorXd neutral = neutral_template();
    l.rest = Eigen::Map<const Eigen::Matrix3Xd>(neutral.data(), 3, kMarkerCount);
    return l;
  }();
  return layout;
}

MarkerLayout marker_layout(std::vector<std::string> names, const Eigen::Matrix3Xd& rest) {
  MarkerLayout layout{std::move(names), rest};
  for (int i = 0; i < layout.size(); ++i) {
    if (const std::optional<int> t = marker_index(layout.names[static_cast<std::size_t>(i)]))
      layout.rest.col(i) = template_layout().rest.col(*t);
  }
  return layout;
}

}  // namespace lasyn
