#pragma once

// How the face skin follows the markers: per Face vertex v, fixed weights W[v][j] such that
//   offset(v) = sum_j W[v][j] * marker_offset_j.
//
// Near the markers the weights come from a radial basis interpolant over geodesic distance on
// the face skin (the avatar's Face vertices), so that an upper-lip marker never pulls the lower
// lip: the shortest skin path between the lips goes round the mouth corner. With the Wendland
// C2 kernel phi(r) = (1 - r/rho)^4 (4 r/rho + 1), rho = kSupport, and Phi the 33 x 33 kernel
// matrix between the markers,
//   W[v] = phi(d(v, .))^T Phi^-1,
// which reproduces every marker's offset exactly at its own vertex (W = identity there).
// That holds within kTrusted of skin from the nearest marker. Beyond it, where a compact
// kernel sags between sparse markers and overshoots where none constrains it, the weights are
// the harmonic extension (harmonic_fill.hpp) of those near the markers, pinned to 0 where the
// face meets the rigid skull or the body and from kRest on; the openings of the mouth and eyes
// are free boundaries, so the fill does not cross them either. On ICT FaceKit this beats the
// interpolant with a smooth falloff from 3 to 6 cm on every expression (jawOpen 37 -> 27 %,
// mouthSmile 29 -> 24 %, cheekSquint 64 -> 55 %; ict_facekit_test.cpp); 1.5 cm is the best
// trusted radius of 1, 1.25, 1.5, 1.75 and 2 cm.
// Face vertices the skin graph cannot reach from any marker (separate shells such as
// eyelashes) copy the weights of the Euclidean-nearest reached vertex, so they ride on the
// skin beneath them.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "render/avatar/avatar_mesh.hpp"

namespace lasyn {

struct MarkerWeights {
  static constexpr double kSupport = 6.0;  // cm of skin
  static constexpr double kTrusted = 1.5;  // cm from the nearest marker: the interpolant holds
  static constexpr double kRest = 10.0;    // cm from the nearest marker: the skin rests

  std::vector<int> vertices;  // the Face vertices, ascending
  // Row i: the weights of vertices[i], one column per marker of marker_set().
  Eigen::Matrix<float, Eigen::Dynamic, kMarkerCount, Eigen::RowMajor> weights;
  // Phi^-1, marker by marker: what the interpolant's error at a marker left out of it takes
  // (rig_cross_validation.hpp).
  Eigen::MatrixXd kernel_inverse;
  // Per vertex of the mesh: the FaceRegion of the geodesically nearest marker on Face vertices,
  // -1 elsewhere.
  std::vector<std::int8_t> regions;
};

// Throws Error when a marker is not on a Face vertex or the markers' kernel matrix is singular
// (two markers on one vertex).
MarkerWeights marker_weights(const AvatarMesh& mesh);

}  // namespace lasyn
