#pragma once

// The head's expression shapes as the rig applies them: positions += sum_k w_k delta_k over the
// shapes of AvatarMesh::expressions, stored by vertex so that vertices can be moved in parallel,
// and the same sum at the 33 marker vertices, which is what the marker offsets are solved
// against and what the marker interpolant must not add a second time.
#include <Eigen/Core>
#include <vector>

#include "render/avatar/avatar_mesh.hpp"

namespace lasyn {

class ExpressionBlend {
 public:
  explicit ExpressionBlend(const AvatarMesh& mesh);

  std::size_t size() const { return static_cast<std::size_t>(at_markers_.cols()); }

  // 99 x n: column k is shape k's displacement at the marker vertices, marker by marker
  // (x, y, z of marker 0, then marker 1, ...), head frame, cm.
  const Eigen::MatrixXd& at_markers() const { return at_markers_; }

  // Adds the weighted shapes to `positions` (the mesh's vertex count). Throws Error unless
  // there is one finite weight per shape.
  void apply(const Eigen::VectorXd& weights, std::vector<Eigen::Vector3f>& positions) const;

  // The weighted shapes' displacement of the markers, 3 x 33.
  Eigen::Matrix3Xd marker_displacement(const Eigen::VectorXd& weights) const;

 private:
  struct Entry {
    int shape;
    Eigen::Vector3f delta;
  };
  std::vector<int> moved_;                // the vertices some shape moves, ascending
  std::vector<std::size_t> entry_begin_;  // per moved vertex, its first entry; one past the end
  std::vector<Entry> entries_;
  Eigen::MatrixXd at_markers_;
};

}  // namespace lasyn
