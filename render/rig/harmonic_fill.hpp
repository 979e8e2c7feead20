#pragma once

// Harmonic interpolation over a triangle mesh: values known at some vertices (pinned) are
// extended over the others (free) by minimising the Dirichlet energy
//   E(u) = 1/2 sum_edges w_ij |u_i - u_j|^2,
// i.e. solving L_ff U_f = -L_fp U_p with the graph Laplacian of the weights w_ij. The weights
// are the cotangent weights (cot a_ij + cot b_ij) / 2 clamped at 0: the clamp keeps every free
// value a convex combination of its neighbours' (no overshoot on the obtuse triangles of a
// marching-cubes mesh) and the system symmetric positive definite. A mesh boundary that is not
// pinned is a free (Neumann) boundary, so the values do not leak across an opening such as the
// mouth. A group of free vertices that touches no pinned one settles at 0.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lasyn {

enum class FillRole : std::uint8_t {
  Outside,  // not part of the surface: triangles touching it are left out
  Pinned,   // keeps its row of `values`
  Free,     // its row is solved for
};

// `values`: one row per vertex (any number of columns); the rows of Free vertices are
// overwritten. Throws Error when the sizes disagree or the factorisation fails.
void harmonic_fill(const std::vector<Eigen::Vector3f>& positions,
                   const std::vector<Eigen::Vector3i>& triangles,
                   const std::vector<FillRole>& roles, Eigen::MatrixXd& values);

}  // namespace lasyn
