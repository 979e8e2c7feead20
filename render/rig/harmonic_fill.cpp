#include "render/rig/harmonic_fill.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>

#include "core/error.hpp"

namespace lasyn {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// The symmetric matrix of clamped cotangent edge weights over the triangles with no Outside
// vertex.
SparseMatrix edge_weights(const std::vector<Eigen::Vector3f>& positions,
                          const std::vector<Eigen::Vector3i>& triangles,
                          const std::vector<FillRole>& roles) {
  std::vector<Eigen::Triplet<double>> entries;
  for (const Eigen::Vector3i& t : triangles) {
    if (roles[t[0]] == FillRole::Outside || roles[t[1]] == FillRole::Outside ||
        roles[t[2]] == FillRole::Outside) {
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3], opposite = t[(k + 2) % 3];
      const Eigen::Vector3d a = (positions[i] - positions[opposite]).cast<double>();
      const Eigen::Vector3d b = (positions[j] - positions[opposite]).cast<double>();
      const double twice_area = a.cross(b).norm();
      if (!(twice_area > 0)) continue;  // a degenerate triangle adds no energy
      const double w = 0.5 * a.dot(b) / twice_area;
      entries.emplace_back(i, j, w);
      entries.emplace_back(j, i, w);
    }
  }
  const auto n = static_cast<Eigen::Index>(positions.size());
  SparseMatrix weights(n, n);
  weights.setFromTriplets(entries.begin(), entries.end());
  for (Eigen::Index c = 0; c < weights.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(weights, c); it; ++it)
      it.valueRef() = std::max(0.0, it.value());
  }
  return weights;
}

}  // namespace

void harmonic_fill(const std::vector<Eigen::Vector3f>& positions,
                   const std::vector<Eigen::Vector3i>& triangles,
                   const std::vector<FillRole>& roles, Eigen::MatrixXd& values) {
  const auto n = static_cast<Eigen::Index>(positions.size());
  if (static_cast<Eigen::Index>(roles.size()) != n || values.rows() != n) {
    throw Error("harmonic fill: positions, roles and values disagree in size");
  }
  std::vector<Eigen::Index> free_index(positions.size(), -1);
  std::vector<Eigen::Index> free_vertices;
  for (Eigen::Index v = 0; v < n; ++v) {
    if (roles[v] != FillRole::Free) continue;
    free_index[v] = static_cast<Eigen::Index>(free_vertices.size());
    free_vertices.push_back(v);
  }
  if (free_vertices.empty()) return;
  const SparseMatrix weights = edge_weights(positions, triangles, roles);

  // L_ff on the free vertices, and -L_fp U_p as the right-hand side. Each diagonal gets a
  // relative 1e-9 extra so that a free group with no pinned neighbour solves to 0, not fails.
  const auto m = static_cast<Eigen::Index>(free_vertices.size());
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, values.cols());
  for (Eigen::Index row = 0; row < m; ++row) {
    double diagonal = 0;
    for (SparseMatrix::InnerIterator it(weights, free_vertices[row]); it; ++it) {
      diagonal += it.value();
      const Eigen::Index j = it.index();
      if (roles[j] == FillRole::Free) {
        entries.emplace_back(row, free_index[j], -it.value());
      } else {
        rhs.row(row) += it.value() * values.row(j);
      }
    }
    entries.emplace_back(row, row, diagonal * (1 + 1e-9) + 1e-12);
  }
  SparseMatrix system(m, m);
  system.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLDLT<SparseMatrix> solver(system);
  if (solver.info() != Eigen::Success) throw Error("harmonic fill: the factorisation failed");
  const Eigen::MatrixXd solution = solver.solve(rhs);
  for (Eigen::Index row = 0; row < m; ++row) values.row(free_vertices[row]) = solution.row(row);
}

}  // namespace lasyn
