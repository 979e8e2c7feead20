#pragma once

// The skin surface of the procedural head: the shape field sampled on a rectilinear grid,
// polygonised by marching cubes, reduced to its one closed piece and Taubin-smoothed.
//
// The grid has `grid_spacing` over the head and neck, coarsening to 0.7 cm over the shoulders
// (|x| > 9.5, y < -13), where the body is smooth, and refined to 0.075 cm across the lip line,
// where the mouth slit (mouth_gap wide) must be resolved to keep the lips apart.
#include "render/avatar/head_parameters.hpp"
#include "render/avatar/head_shape_field.hpp"
#include "render/avatar/marching_cubes.hpp"

namespace lasyn {

TriangleMesh build_skin_surface(const HeadShapeField& field, const HeadParameters& p);

}  // namespace lasyn
