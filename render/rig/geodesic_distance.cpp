#include "render/rig/geodesic_distance.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <queue>

#include "core/error.hpp"

namespace lasyn {
namespace {

using Edge = std::pair<int, int>;

// Every side of the member triangles with the vertex opposite it, sorted so that the (at most
// two) triangles sharing a side are neighbours in the list.
std::vector<std::array<int, 3>> member_sides(const std::vector<Eigen::Vector3i>& triangles,
                                             const std::vector<bool>& members) {
  std::vector<std::array<int, 3>> sides;
  for (const Eigen::Vector3i& t : triangles) {
    if (!members[t[0]] || !members[t[1]] || !members[t[2]]) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      sides.push_back({std::min(a, b), std::max(a, b), t[(k + 2) % 3]});
    }
  }
  std::sort(sides.begin(), sides.end());
  return sides;
}

std::vector<Edge> graph_edges(const std::vector<Eigen::Vector3i>& triangles,
                              const std::vector<bool>& members) {
  const auto sides = member_sides(triangles, members);
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < sides.size(); ++i) {
    const bool repeat = i > 0 && sides[i][0] == sides[i - 1][0] && sides[i][1] == sides[i - 1][1];
    if (!repeat) {
      edges.emplace_back(sides[i][0], sides[i][1]);
    } else if (sides[i][2] != sides[i - 1][2]) {
      edges.emplace_back(sides[i][2], sides[i - 1][2]);  // the chord across the shared side
    }
  }
  return edges;
}

}  // namespace

SurfaceGraph::SurfaceGraph(const std::vector<Eigen::Vector3f>& positions,
                           const std::vector<Eigen::Vector3i>& triangles,
                           const std::vector<bool>& members)
    : members_(members.empty() ? std::vector<bool>(positions.size(), true) : members) {
  const int n = static_cast<int>(positions.size());
  if (members_.size() != positions.size()) {
    throw Error(fmt::format("surface graph: {} membership flags for {} vertices", members.size(),
                            positions.size()));
  }
  for (const Eigen::Vector3i& t : triangles) {
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      throw Error(fmt::format("surface graph: triangle ({}, {}, {}) is out of range of {} vertices",
                              t[0], t[1], t[2], n));
    }
  }
  const std::vector<Edge> edges = graph_edges(triangles, members_);
  offsets_.assign(n + 1, 0);
  for (const auto& [a, b] : edges) ++offsets_[a + 1], ++offsets_[b + 1];
  for (int v = 0; v < n; ++v) offsets_[v + 1] += offsets_[v];
  neighbours_.resize(offsets_[n]);
  lengths_.resize(offsets_[n]);
  std::vector<int> fill(offsets_.begin(), offsets_.end() - 1);
  for (const auto& [a, b] : edges) {
    const double length = (positions[a] - positions[b]).cast<double>().norm();
    neighbours_[fill[a]] = b, lengths_[fill[a]++] = length;
    neighbours_[fill[b]] = a, lengths_[fill[b]++] = length;
  }
}

std::vector<double> SurfaceGraph::distances(int source, double limit) const {
  const double infinity = std::numeric_limits<double>::infinity();
  if (source < 0 || static_cast<std::size_t>(source) >= vertex_count()) {
    throw Error(fmt::format("surface graph: source vertex {} of {}", source, vertex_count()));
  }
  std::vector<double> distance(vertex_count(), infinity);
  if (!members_[source]) return distance;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  distance[source] = 0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (int e = offsets_[v]; e < offsets_[v + 1]; ++e) {
      const double next = d + lengths_[e];
      const int w = neighbours_[e];
      if (next <= limit && next < distance[w]) {
        distance[w] = next;
        queue.emplace(next, w);
      }
    }
  }
  return distance;
}

}  // namespace lasyn
