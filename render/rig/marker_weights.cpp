#include "render/rig/marker_weights.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "render/rig/geodesic_distance.hpp"
#include "render/rig/harmonic_fill.hpp"

namespace lasyn {
namespace {

double wendland(double distance) {
  const double r = distance / MarkerWeights::kSupport;
  if (!(r < 1.0)) return 0.0;  // also for unreachable (infinite) distances
  return std::pow(1.0 - r, 4) * (4.0 * r + 1.0);
}

// The kernel between a vertex and every marker, from the vertex's column of skin distances.
Eigen::RowVectorXd kernel_row(const Eigen::VectorXd& distances) {
  Eigen::RowVectorXd kernel(kMarkerCount);
  for (int m = 0; m < kMarkerCount; ++m) kernel[m] = wendland(distances[m]);
  return kernel;
}

// A Face vertex the skin graph reaches keeps the interpolant near the markers, rests far from
// them and is filled in between; the rigid skull and the body hold the face's border still.
FillRole fill_role(RigPart part, double nearest_marker) {
  if (part == RigPart::Skull || part == RigPart::Body) return FillRole::Pinned;
  if (part != RigPart::Face || !std::isfinite(nearest_marker)) return FillRole::Outside;
  return nearest_marker < MarkerWeights::kTrusted || nearest_marker >= MarkerWeights::kRest
             ? FillRole::Pinned
             : FillRole::Free;
}

std::vector<bool> face_members(const AvatarMesh& mesh) {
  std::vector<bool> members(mesh.vertex_count());
  for (std::size_t v = 0; v < members.size(); ++v) members[v] = mesh.parts[v] == RigPart::Face;
  return members;
}

// Row m: skin distances from marker m's vertex to every vertex.
Eigen::MatrixXd marker_distances(const AvatarMesh& mesh, const std::vector<bool>& members) {
  const SurfaceGraph graph(mesh.positions, mesh.triangles, members);
  Eigen::MatrixXd distances(kMarkerCount, mesh.vertex_count());
  parallel_for(kMarkerCount, [&](std::size_t m) {
    const std::vector<double> d = graph.distances(mesh.marker_vertices[m]);
    distances.row(m) = Eigen::Map<const Eigen::RowVectorXd>(d.data(), d.size());
  });
  return distances;
}

Eigen::MatrixXd inverse_kernel(const AvatarMesh& mesh, const Eigen::MatrixXd& distances) {
  Eigen::MatrixXd kernel(kMarkerCount, kMarkerCount);
  for (int i = 0; i < kMarkerCount; ++i) {
    for (int j = 0; j < kMarkerCount; ++j) {
      kernel(i, j) = wendland(distances(i, mesh.marker_vertices[j]));
    }
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(kernel);
  if (!lu.isInvertible() || lu.rcond() < 1e-10) {
    throw Error(
        "face rig: the markers' interpolation matrix is singular (markers sharing a "
        "vertex?)");
  }
  return lu.inverse();
}

// Index into `reached` of the Euclidean-nearest vertex to p.
std::size_t nearest_of(const AvatarMesh& mesh, const std::vector<int>& reached,
                       const Eigen::Vector3f& p) {
  std::size_t best = 0;
  float best_distance = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < reached.size(); ++i) {
    const float d = (mesh.positions[reached[i]] - p).squaredNorm();
    if (d < best_distance) best_distance = d, best = i;
  }
  return best;
}

void adopt_unreached(const AvatarMesh& mesh, const Eigen::MatrixXd& distances,
                     MarkerWeights& result) {
  std::vector<int> reached_rows, unreached_rows, reached_vertices;
  for (std::size_t i = 0; i < result.vertices.size(); ++i) {
    const bool reached = std::isfinite(distances.col(result.vertices[i]).minCoeff());
    (reached ? reached_rows : unreached_rows).push_back(static_cast<int>(i));
    if (reached) reached_vertices.push_back(result.vertices[i]);
  }
  if (reached_rows.empty()) return;
  parallel_for(unreached_rows.size(), [&](std::size_t k) {
    const int row = unreached_rows[k];
    const int v = result.vertices[row];
    const int source = reached_rows[nearest_of(mesh, reached_vertices, mesh.positions[v])];
    result.weights.row(row) = result.weights.row(source);
    result.regions[v] = result.regions[result.vertices[source]];
  });
}

}  // namespace

MarkerWeights marker_weights(const AvatarMesh& mesh) {
  const std::vector<bool> members = face_members(mesh);
  for (int m = 0; m < kMarkerCount; ++m) {
    if (!members[mesh.marker_vertices[m]]) {
      throw Error(fmt::format("face rig: marker {} is bound to vertex {}, which is not face skin",
                              marker_set()[m].name, mesh.marker_vertices[m]));
    }
  }
  const Eigen::MatrixXd distances = marker_distances(mesh, members);
  const Eigen::MatrixXd inverse = inverse_kernel(mesh, distances);

  // Per vertex of the mesh, its weights: the interpolant's near the markers, harmonic beyond.
  const auto vertex_count = static_cast<Eigen::Index>(mesh.vertex_count());
  Eigen::MatrixXd all = Eigen::MatrixXd::Zero(vertex_count, kMarkerCount);
  std::vector<FillRole> roles(mesh.vertex_count());
  MarkerWeights result;
  result.kernel_inverse = inverse;
  result.regions.assign(mesh.vertex_count(), -1);
  for (Eigen::Index v = 0; v < vertex_count; ++v) {
    Eigen::Index nearest = 0;
    const double d_min = distances.col(v).minCoeff(&nearest);
    roles[v] = fill_role(mesh.parts[v], d_min);
    if (!members[v]) continue;
    result.vertices.push_back(static_cast<int>(v));
    if (!std::isfinite(d_min)) continue;
    result.regions[v] = static_cast<std::int8_t>(marker_set()[nearest].region);
    if (d_min < MarkerWeights::kTrusted) all.row(v) = kernel_row(distances.col(v)) * inverse;
  }
  harmonic_fill(mesh.positions, mesh.triangles, roles, all);
  result.weights.resize(static_cast<Eigen::Index>(result.vertices.size()), kMarkerCount);
  for (std::size_t i = 0; i < result.vertices.size(); ++i) {
    result.weights.row(static_cast<Eigen::Index>(i)) = all.row(result.vertices[i]).cast<float>();
  }
  adopt_unreached(mesh, distances, result);
  return result;
}

}  // namespace lasyn
