#pragma once

// Taubin's lambda|mu smoothing of a triangle mesh: each pass moves every vertex towards the
// mean of its edge neighbours by lambda (> 0), then away by mu (< -lambda), which removes the
// faceting of marching cubes without the shrinkage of plain Laplacian smoothing (the pass
// band is below k = 1/lambda + 1/mu).
#include <vector>

#include "render/avatar/marching_cubes.hpp"

namespace lasyn {

void taubin_smooth(TriangleMesh& mesh, int passes, float lambda = 0.5f, float mu = -0.53f);

// The mesh restricted to its largest edge-connected piece (by triangle count).
TriangleMesh largest_component(const TriangleMesh& mesh);

// Per vertex, the indices of its edge neighbours.
std::vector<std::vector<int>> vertex_neighbours(const TriangleMesh& mesh);

}  // namespace lasyn
