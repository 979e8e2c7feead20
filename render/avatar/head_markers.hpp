#pragma once

// Binding the template markers to the procedural skin.
//
// Each marker takes the nearest skin vertex of its region (upper-lip markers a vertex above
// the lip line, lower-lip markers one below it; never the cavity or the hair cap), and that
// vertex is moved exactly onto the template position, its one-ring neighbours by half and its
// two-ring by a quarter of the same displacement, so that the avatar's marker layout is the
// template itself. The shape field already passes through the markers, so these moves are
// of the order of the marching-cubes discretisation (a tenth of the grid spacing).
#include <array>
#include <vector>

#include "face/marker_set.hpp"
#include "render/avatar/head_shape_field.hpp"
#include "render/avatar/marching_cubes.hpp"

namespace lasyn {

// Moves skin vertices as described and returns each marker's vertex.
std::array<int, kMarkerCount> bind_markers(TriangleMesh& skin, const HeadShapeField& field);

}  // namespace lasyn
