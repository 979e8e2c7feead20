#pragma once

// The closed-lid pose of one eye of the procedural head.
//
// Lid skin turns about the horizontal axis through the eye centre, which keeps it at its
// distance from the eyeball: in the plane x = const a vertex at elevation theta (atan2 of its
// height and depth relative to the centre) moves to theta - alpha. The margins of the fissure
// (head_parameters.hpp lid_margins, at elevations theta_u above and theta_l below) meet at
// theta_m = theta_l + 0.25 (theta_u - theta_l) (each overshooting it by 0.07 rad so no slit
// stays open): the upper lid does most of a blink. Upper-lid
// skin turns by theta_u - theta_m at the margin, fading smoothly to nothing 1.1 rad above it
// (the fade is slow enough that the lid never folds); the lower lid rises by theta_m - theta_l,
// fading over 0.6 rad below; both fade out beyond 1.3 cm from the eyeball's surface. Lid vertices
// outside the eyeball are kept kCorneaBulge + 0.04 cm off it, clear of the cornea.
#include <Eigen/Core>
#include <vector>

#include "render/avatar/avatar_mesh.hpp"
#include "render/avatar/head_parameters.hpp"

namespace lasyn {

// Positions of all vertices with the eye of `side` (+1 left, -1 right) closed; only Face
// vertices among the first `skin_vertices` move.
std::vector<Eigen::Vector3f> closed_eyelid_pose(const AvatarMesh& mesh, std::size_t skin_vertices,
                                                const HeadParameters& p, int side);

}  // namespace lasyn
