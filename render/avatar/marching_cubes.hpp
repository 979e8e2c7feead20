#pragma once

// Iso-surface extraction from a scalar field sampled on a rectilinear grid (marching cubes).
//
// The field is sampled at the nodes (xs[i], ys[j], zs[k]) of a grid whose spacing may vary along
// each axis (finer where detail matters); value(i, j, k) = values[i + nx * (j + ny * k)]. Inside
// is where value < iso. Every grid edge whose ends straddle the iso value carries one vertex,
// placed by linear interpolation and shared by the cells around that edge, so a field that is
// outside everywhere on the grid's boundary yields a closed, watertight, manifold surface.
// Triangles wind counter-clockwise seen from outside (the side of larger values), so the signed
// volume they enclose is positive.
//
// The cell table is derived rather than tabulated: in each cell the crossing points are joined
// pairwise on each face (a face whose two inside corners are diagonal keeps them apart, a rule
// that depends on the face alone, so the two cells sharing it agree), the face segments chain
// into closed loops, and each loop is fanned into triangles.
#include <Eigen/Core>
#include <vector>

namespace lasyn {

struct RectilinearField {
  std::vector<float> xs, ys, zs;  // node coordinates along each axis, strictly increasing
  std::vector<float> values;      // xs.size() * ys.size() * zs.size(), x fastest

  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return i + xs.size() * (j + ys.size() * k);
  }
};

struct TriangleMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3i> triangles;
};

// Throws Error if the axes are shorter than 2 nodes or not increasing, or the value count or a
// value's finiteness is wrong.
TriangleMesh marching_cubes(const RectilinearField& field, float iso = 0.0f);

// The volume enclosed by a closed mesh, positive when it winds counter-clockwise from outside.
double signed_volume(const TriangleMesh& mesh);
double surface_area(const TriangleMesh& mesh);

}  // namespace lasyn
