#include "render/avatar/head_markers.hpp"

#include <limits>
#include <set>

#include "render/avatar/head_parameters.hpp"
#include "render/avatar/head_smoothing.hpp"

namespace lasyn {
namespace {

enum class Lip { None, Upper, Lower };

Lip lip_of(std::string_view name) {
  if (name.starts_with("UPPER_LIP")) return Lip::Upper;
  if (name.starts_with("LOWER_LIP")) return Lip::Lower;
  return Lip::None;
}

bool eligible(const Eigen::Vector3f& q, Lip lip, const HeadShapeField& field) {
  if (field.cavity(q) < 0.12f || field.above_hairline(q) > 0) return false;
  if (lip == Lip::Upper) return q.y() > lip_line_y(q.x());
  if (lip == Lip::Lower) return q.y() < lip_line_y(q.x());
  return true;
}

}  // namespace

std::array<int, kMarkerCount> bind_markers(TriangleMesh& skin, const HeadShapeField& field) {
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(skin);
  std::array<int, kMarkerCount> bound{};
  for (int m = 0; m < kMarkerCount; ++m) {
    const MarkerInfo& info = marker_set()[m];
    const Eigen::Vector3f target(static_cast<float>(info.x), static_cast<float>(info.y),
                                 static_cast<float>(info.z));
    const Lip lip = lip_of(info.name);
    float best = std::numeric_limits<float>::max();
    for (std::size_t v = 0; v < skin.positions.size(); ++v) {
      const float d = (skin.positions[v] - target).squaredNorm();
      if (d < best && eligible(skin.positions[v], lip, field)) {
        best = d;
        bound[m] = static_cast<int>(v);
      }
    }
    const int v = bound[m];
    const Eigen::Vector3f shift = target - skin.positions[v];
    std::set<int> ring2;
    for (int n : neighbours[v]) ring2.insert(neighbours[n].begin(), neighbours[n].end());
    for (int n : neighbours[v]) ring2.erase(n);
    ring2.erase(v);
    for (int n : ring2) skin.positions[n] += 0.25f * shift;
    for (int n : neighbours[v]) skin.positions[n] += 0.5f * shift;
    skin.positions[v] = target;
  }
  return bound;
}

}  // namespace lasyn
