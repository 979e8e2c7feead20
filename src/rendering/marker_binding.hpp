#pragma once

// How an actor's markers, whatever their set, drive the avatar's rig, which is built on the
// template's 33 (face/marker_set.hpp).
//
// The template markers the actor has are retargeted onto the avatar's (rig/retargeting.hpp):
// similarity then thin-plate warp of the actor's neutral face onto the avatar's layout. Every
// other marker of the actor is bound to the avatar where that warp takes its neutral position.
// A frame's displacements at all the bound markers then give the rig its 33 offsets: a template
// marker the actor has moves by its own displacement, one the actor lacks by a Gaussian-weighted
// mean (1 cm standard deviation) of the displacements of the bound markers near its place.
// With exactly the template's markers this is the retargeting alone.
#include <Eigen/Core>
#include <vector>

#include "face/marker_layout.hpp"
#include "render/rig/retargeting.hpp"

namespace lasyn {

class MarkerBinding {
 public:
  // `actor_neutral` 3 x layout.size(), head frame; `avatar_layout` 3 x 33, the avatar's marker
  // positions. Throws Error unless the actor has at least 4 of the template's markers, not all
  // in one plane.
  MarkerBinding(const MarkerLayout& layout, const Eigen::Matrix3Xd& actor_neutral,
                const Eigen::Matrix3Xd& avatar_layout);

  // 3 x 33 displacements of the avatar's markers from one frame's actor markers (3 x n).
  Eigen::Matrix3Xd offsets(const Eigen::Matrix3Xd& actor_markers) const;

  // 3 x n: where each of the actor's markers sits on the avatar at rest.
  const Eigen::Matrix3Xd& bound_positions() const { return bound_; }

 private:
  std::vector<int> template_of_;  // per template marker, its actor marker or -1
  Retargeting retargeting_;
  Eigen::Matrix3Xd bound_;
  Eigen::MatrixXd fill_;  // n x 33: each missing template marker's weights of the bound ones
};

}  // namespace lasyn
