#include "render/avatar/head_smoothing.hpp"

#include <algorithm>

#include "render/avatar/disjoint_sets.hpp"

namespace lasyn {

std::vector<std::vector<int>> vertex_neighbours(const TriangleMesh& mesh) {
  std::vector<std::vector<int>> neighbours(mesh.positions.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      neighbours[t[k]].push_back(t[(k + 1) % 3]);
      neighbours[t[k]].push_back(t[(k + 2) % 3]);
    }
  }
  for (std::vector<int>& n : neighbours) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return neighbours;
}

namespace {

void umbrella_step(std::vector<Eigen::Vector3f>& positions,
                   const std::vector<std::vector<int>>& neighbours, float factor) {
  std::vector<Eigen::Vector3f> moved = positions;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    if (neighbours[v].empty()) continue;
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (int n : neighbours[v]) mean += positions[n];
    mean /= static_cast<float>(neighbours[v].size());
    moved[v] = positions[v] + factor * (mean - positions[v]);
  }
  positions.swap(moved);
}

}  // namespace

void taubin_smooth(TriangleMesh& mesh, int passes, float lambda, float mu) {
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(mesh);
  for (int pass = 0; pass < passes; ++pass) {
    umbrella_step(mesh.positions, neighbours, lambda);
    umbrella_step(mesh.positions, neighbours, mu);
  }
}

TriangleMesh largest_component(const TriangleMesh& mesh) {
  DisjointSets pieces(mesh.positions.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 1; k < 3; ++k) pieces.join(t[k], t[0]);
  }
  std::vector<int> size(mesh.positions.size(), 0);
  for (const Eigen::Vector3i& t : mesh.triangles) ++size[pieces.root(t[0])];
  const int keep = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  TriangleMesh out;
  std::vector<int> remap(mesh.positions.size(), -1);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (pieces.root(t[0]) != keep) continue;
    Eigen::Vector3i u;
    for (int k = 0; k < 3; ++k) {
      int& r = remap[t[k]];
      if (r < 0) {
        r = static_cast<int>(out.positions.size());
        out.positions.push_back(mesh.positions[t[k]]);
      }
      u[k] = r;
    }
    out.triangles.push_back(u);
  }
  return out;
}

}  // namespace lasyn
