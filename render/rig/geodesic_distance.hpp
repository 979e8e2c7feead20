#pragma once

// Distances along a triangle mesh's surface, restricted to a subset of its vertices.
//
// The graph has an edge for every triangle side whose two ends are members, plus, across every
// side shared by two member triangles, a chord joining the two opposite vertices. Dijkstra on
// the sides alone can only step in the three directions of a regular triangulation; the chords
// add three more, while a path still never leaves the member triangles, so restricting the
// subset to the skin keeps paths from jumping across the mouth or an eye slit. The result is
// never shorter than the true geodesic and, on a grid of diagonally split squares, 3.3% longer
// on average, 8.2% at worst (halfway between two step directions). Edge lengths
// are Euclidean (cm for an avatar).
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace lasyn {

class SurfaceGraph {
 public:
  // `members`: per vertex, whether paths may pass it (empty: all vertices). A triangle counts
  // only when its three vertices are members.
  SurfaceGraph(const std::vector<Eigen::Vector3f>& positions,
               const std::vector<Eigen::Vector3i>& triangles, const std::vector<bool>& members);

  std::size_t vertex_count() const { return offsets_.size() - 1; }

  // Shortest-path length from `source` to every vertex: infinity where unreachable, outside the
  // subset, or farther than `limit` (the search stops there, which makes short ranges cheap).
  std::vector<double> distances(int source,
                                double limit = std::numeric_limits<double>::infinity()) const;

 private:
  // Compressed adjacency: the neighbours of v are neighbours_[offsets_[v] .. offsets_[v+1]).
  std::vector<int> offsets_;
  std::vector<int> neighbours_;
  std::vector<double> lengths_;
  std::vector<bool> members_;
};

}  // namespace lasyn
