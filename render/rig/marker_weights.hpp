#pragma once

// How the face skin follows the markers: per Face vertex v, fixed weights W[v][j] such that
//   offset(v) = sum_j W[v][j] * marker_offset_j.
//
// The weights come from a radial basis interpolant over geodesic distance on the face skin
// (the avatar's Face vertices), so that an upper-lip marker never pulls the lower lip: the
// shortest skin path between the lips goes round the mouth corner. With the Wendland C2
// kernel phi(r) = (1 - r/rho)^4 (4 r/rho + 1), rho = kSupport, and Phi the 33 x 33 kernel
// matrix between the markers,
//   W[v] = falloff(d_min(v)) * phi(d(v, .))^T Phi^-1,
// which reproduces every marker's offset exactly at its own vertex (W = identity there).
// falloff is 1 within kFalloffStart of the nearest marker and eases to 0 at kFalloffEnd:
// without it the interpolant overshoots where no marker constrains it (the back of the
// cheeks, the neck, the inside of the mouth). On ICT FaceKit easing over 3..6 cm beats 2..4 cm
// on every expression (the skin a few cm past the outer markers still moves with them).
// Face vertices the skin graph cannot reach from any marker (separate shells such as
// eyelashes) copy the weights of the Euclidean-nearest reached vertex, so they ride on the
// skin beneath them.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "avatar/avatar_mesh.hpp"

namespace lasyn {

struct MarkerWeights {
  static constexpr double kSupport = 6.0;       // cm of skin
  static constexpr double kFalloffStart = 3.0;  // cm from the nearest marker
  static constexpr double kFalloffEnd = 6.0;

  std::vector<int> vertices;  // the Face vertices, ascending
  // Row i: the weights of vertices[i], one column per marker of marker_set().
  Eigen::Matrix<float, Eigen::Dynamic, kMarkerCount, Eigen::RowMajor> weights;
  // Per vertex of the mesh: the FaceRegion of the geodesically nearest marker on Face vertices,
  // -1 elsewhere.
  std::vector<std::int8_t> regions;
};

// Throws Error when a marker is not on a Face vertex or the markers' kernel matrix is singular
// (two markers on one vertex).
MarkerWeights marker_weights(const AvatarMesh& mesh);

}  // namespace lasyn
