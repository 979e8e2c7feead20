#include "render/avatar/marching_cubes.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

// Cube corners are numbered by bits: bit 0 is +x, bit 1 is +y, bit 2 is +z. Edge e runs along
// axis e / 4; its other two coordinates are the bits of e % 4.
struct CubeEdge {
  int axis;
  int corner0, corner1;
};

constexpr std::array<CubeEdge, 12> make_edges() {
  std::array<CubeEdge, 12> edges{};
  for (int e = 0; e < 12; ++e) {
    const int axis = e / 4, m = e % 4;
    const int b1 = axis == 0 ? 1 : 0, b2 = axis == 2 ? 1 : 2;
    const int c0 = ((m & 1) << b1) | (((m >> 1) & 1) << b2);
    edges[e] = {axis, c0, c0 | (1 << axis)};
  }
  return edges;
}
constexpr std::array<CubeEdge, 12> kEdges = make_edges();

Eigen::Vector3f corner_position(int c) {
  return {static_cast<float>(c & 1), static_cast<float>((c >> 1) & 1),
          static_cast<float>((c >> 2) & 1)};
}

Eigen::Vector3f edge_midpoint(int e) {
  return 0.5f * (corner_position(kEdges[e].corner0) + corner_position(kEdges[e].corner1));
}

// A loop of crossed edges, counter-clockwise seen from outside, fanned from loop[apex], or
// from a new vertex at its centroid when apex < 0.
struct CellLoop {
  std::vector<int> edges;
  int apex;
};
using CellLoops = std::vector<CellLoop>;

bool share_face(int e1, int e2) {
  for (int axis = 0; axis < 3; ++axis) {
    const CubeEdge &a = kEdges[e1], &b = kEdges[e2];
    if (a.axis != axis && b.axis != axis &&
        ((a.corner0 >> axis) & 1) == ((b.corner0 >> axis) & 1)) {
      return true;
    }
  }
  return false;
}

// A fan diagonal between two vertices on one cell face could be made again by the neighbour
// across that face, giving an edge four triangles; a diagonal across the cell's interior
// cannot. So the apex must see every other loop vertex through the interior.
int fan_apex(const std::vector<int>& loop) {
  const int n = static_cast<int>(loop.size());
  for (int apex = 0; apex < n; ++apex) {
    bool interior = true;
    for (int k = 2; k + 1 < n && interior; ++k)
      interior = !share_face(loop[apex], loop[(apex + k) % n]);
    if (interior) return apex;
  }
  return -1;
}

// Adds to `next` the face's segments, each oriented so that its edge's inside corner lies on
// the segment's right seen from outside the cube: the convention that makes the chained loops
// wind counter-clockwise around the outward (increasing-value) side.
void add_face_segments(int axis, int side, int inside_mask, std::array<int, 12>& next) {
  std::vector<int> crossed;
  for (int e = 0; e < 12; ++e) {
    const CubeEdge& edge = kEdges[e];
    if (edge.axis == axis || ((edge.corner0 >> axis) & 1) != side) continue;
    if (((inside_mask >> edge.corner0) & 1) != ((inside_mask >> edge.corner1) & 1)) {
      crossed.push_back(e);
    }
  }
  std::vector<std::pair<int, int>> segments;
  if (crossed.size() == 2) {
    segments.emplace_back(crossed[0], crossed[1]);
  } else if (crossed.size() == 4) {
    // Diagonal inside corners stay apart: each segment cuts off one inside corner.
    for (int c = 0; c < 8; ++c) {
      if (((c >> axis) & 1) != side || !((inside_mask >> c) & 1)) continue;
      std::vector<int> around;
      for (int e : crossed) {
        if (kEdges[e].corner0 == c || kEdges[e].corner1 == c) around.push_back(e);
      }
      segments.emplace_back(around[0], around[1]);
    }
  }
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  normal[axis] = side ? 1.0f : -1.0f;
  for (auto [p, q] : segments) {
    const CubeEdge& edge = kEdges[p];
    const int inside = ((inside_mask >> edge.corner0) & 1) ? edge.corner0 : edge.corner1;
    const Eigen::Vector3f from = edge_midpoint(p);
    const float turn = (edge_midpoint(q) - from).cross(corner_position(inside) - from).dot(normal);
    if (turn > 0) std::swap(p, q);
    next[p] = q;
  }
}

CellLoops cell_loops(int inside_mask) {
  std::array<int, 12> next;
  next.fill(-1);
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) add_face_segments(axis, side, inside_mask, next);
  }
  CellLoops loops;
  std::array<bool, 12> used{};
  for (int start = 0; start < 12; ++start) {
    if (next[start] < 0 || used[start]) continue;
    std::vector<int> loop;
    for (int e = start; !used[e]; e = next[e]) {
      used[e] = true;
      loop.push_back(e);
    }
    const int apex = fan_apex(loop);
    loops.push_back({std::move(loop), apex});
  }
  return loops;
}

const std::array<CellLoops, 256>& cell_table() {
  static const std::array<CellLoops, 256> table = [] {
    std::array<CellLoops, 256> t;
    for (int mask = 0; mask < 256; ++mask) t[mask] = cell_loops(mask);
    return t;
  }();
  return table;
}

void check_axis(const std::vector<float>& axis, char name) {
  if (axis.size() < 2) throw Error(fmt::format("marching cubes: the {} axis has < 2 nodes", name));
  for (std::size_t i = 1; i < axis.size(); ++i) {
    if (!(axis[i] > axis[i - 1])) {
      throw Error(fmt::format("marching cubes: the {} axis is not increasing at node {}", name, i));
    }
  }
}

void check_field(const RectilinearField& field) {
  check_axis(field.xs, 'x');
  check_axis(field.ys, 'y');
  check_axis(field.zs, 'z');
  const std::size_t count = field.xs.size() * field.ys.size() * field.zs.size();
  if (field.values.size() != count) {
    throw Error(fmt::format("marching cubes: {} values for {} nodes", field.values.size(), count));
  }
  for (float v : field.values) {
    if (!std::isfinite(v)) throw Error("marching cubes: a field value is not finite");
  }
}

// Builds the surface cell by cell, creating each edge's vertex the first time a cell asks.
class Extractor {
 public:
  Extractor(const RectilinearField& field, float iso)
      : field_(field), iso_(iso), edge_vertex_(3 * field.values.size(), -1) {}

  TriangleMesh run() {
    const std::size_t nx = field_.xs.size(), ny = field_.ys.size(), nz = field_.zs.size();
    for (std::size_t k = 0; k + 1 < nz; ++k) {
      for (std::size_t j = 0; j + 1 < ny; ++j) {
        for (std::size_t i = 0; i + 1 < nx; ++i) polygonise_cell(i, j, k);
      }
    }
    return std::move(mesh_);
  }

 private:
  std::size_t corner_node(std::size_t i, std::size_t j, std::size_t k, int c) const {
    return field_.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
  }

  void polygonise_cell(std::size_t i, std::size_t j, std::size_t k) {
    int mask = 0;
    for (int c = 0; c < 8; ++c) {
      if (field_.values[corner_node(i, j, k, c)] < iso_) mask |= 1 << c;
    }
    if (mask == 0 || mask == 255) return;
    for (const CellLoop& loop : cell_table()[mask]) {
      const int n = static_cast<int>(loop.edges.size());
      std::array<int, 12> ids;
      for (int m = 0; m < n; ++m) ids[m] = edge_vertex(i, j, k, loop.edges[m]);
      if (loop.apex >= 0) {
        for (int m = 1; m + 1 < n; ++m) {
          mesh_.triangles.emplace_back(ids[loop.apex], ids[(loop.apex + m) % n],
                                       ids[(loop.apex + m + 1) % n]);
        }
      } else {
        fan_from_centroid(ids, n);
      }
    }
  }

  void fan_from_centroid(const std::array<int, 12>& ids, int n) {
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (int m = 0; m < n; ++m) centroid += mesh_.positions[ids[m]];
    const int centre = static_cast<int>(mesh_.positions.size());
    mesh_.positions.push_back(centroid / static_cast<float>(n));
    for (int m = 0; m < n; ++m) mesh_.triangles.emplace_back(centre, ids[m], ids[(m + 1) % n]);
  }

  Eigen::Vector3f node_position(std::size_t node) const {
    const std::size_t nx = field_.xs.size(), ny = field_.ys.size();
    return {field_.xs[node % nx], field_.ys[(node / nx) % ny], field_.zs[node / (nx * ny)]};
  }

  int edge_vertex(std::size_t i, std::size_t j, std::size_t k, int e) {
    const CubeEdge& edge = kEdges[e];
    const std::size_t n0 = corner_node(i, j, k, edge.corner0);
    int& id = edge_vertex_[3 * n0 + edge.axis];
    if (id >= 0) return id;
    const std::size_t n1 = corner_node(i, j, k, edge.corner1);
    const float v0 = field_.values[n0], v1 = field_.values[n1];
    // Kept off the nodes so that vertices of edges meeting at a node never coincide.
    const float t = std::clamp((iso_ - v0) / (v1 - v0), 0.01f, 0.99f);
    id = static_cast<int>(mesh_.positions.size());
    mesh_.positions.push_back((1 - t) * node_position(n0) + t * node_position(n1));
    return id;
  }

  const RectilinearField& field_;
  float iso_;
  std::vector<int> edge_vertex_;
  TriangleMesh mesh_;
};

}  // namespace

TriangleMesh marching_cubes(const RectilinearField& field, float iso) {
  check_field(field);
  return Extractor(field, iso).run();
}

double signed_volume(const TriangleMesh& mesh) {
  double volume = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[t[2]].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[t[2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

}  // namespace lasyn
