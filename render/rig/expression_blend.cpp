#include "render/rig/expression_blend.hpp"

#include <fmt/format.h>

#include <map>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace lasyn {

ExpressionBlend::ExpressionBlend(const AvatarMesh& mesh)
    : at_markers_(Eigen::MatrixXd::Zero(3 * kMarkerCount, mesh.expressions.size())) {
  std::map<int, std::vector<Entry>> by_vertex;
  for (std::size_t k = 0; k < mesh.expressions.size(); ++k) {
    const ExpressionShape& shape = mesh.expressions[k];
    for (std::size_t i = 0; i < shape.vertices.size(); ++i) {
      by_vertex[shape.vertices[i]].push_back({static_cast<int>(k), shape.deltas[i]});
    }
  }
  for (const auto& [vertex, entries] : by_vertex) {
    moved_.push_back(vertex);
    entry_begin_.push_back(entries_.size());
    entries_.insert(entries_.end(), entries.begin(), entries.end());
  }
  entry_begin_.push_back(entries_.size());
  for (int m = 0; m < kMarkerCount; ++m) {
    const auto found = by_vertex.find(mesh.marker_vertices[m]);
    if (found == by_vertex.end()) continue;
    for (const Entry& entry : found->second) {
      at_markers_.block<3, 1>(3 * m, entry.shape) = entry.delta.cast<double>();
    }
  }
}

void ExpressionBlend::apply(const Eigen::VectorXd& weights,
                            std::vector<Eigen::Vector3f>& positions) const {
  if (static_cast<std::size_t>(weights.size()) != size() || !weights.allFinite()) {
    throw Error(fmt::format("expression weights: {} given for {} shapes, or not finite",
                            weights.size(), size()));
  }
  const Eigen::VectorXf w = weights.cast<float>();
  constexpr std::size_t kChunk = 4096;  // moved vertices per task, as the face rig's
  parallel_for_chunks(moved_.size(), kChunk, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (std::size_t e = entry_begin_[i]; e < entry_begin_[i + 1]; ++e) {
        sum += w[entries_[e].shape] * entries_[e].delta;
      }
      positions[moved_[i]] += sum;
    }
  });
}

Eigen::Matrix3Xd ExpressionBlend::marker_displacement(const Eigen::VectorXd& weights) const {
  const Eigen::VectorXd stacked = at_markers_ * weights;
  return Eigen::Map<const Eigen::Matrix3Xd>(stacked.data(), 3, kMarkerCount);
}

}  // namespace lasyn
