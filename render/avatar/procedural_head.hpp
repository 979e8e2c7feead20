#pragma once

// The default avatar: a realistic adult male head, neck and shoulders generated from named
// numeric parameters, with no asset.
//
// The skin (face, scalp, ears, neck, shoulders, the lips' inner surface and the mouth cavity's
// wall) is one closed, watertight surface: the implicit field of head_shape_field.hpp,
// polygonised by marching cubes on a grid graded finer at the lip line, Taubin-smoothed, then
// nudged so that the template markers lie exactly on vertices. Separate closed meshes add the
// eyeballs (sclera, iris and pupil by albedo), the teeth on upper and lower arches, the gums
// and the tongue. Materials are per triangle, albedo (linear RGB) and rig parts per vertex; the
// closed-lid pose of each eye is given as blink_left / blink_right.
//
// Parameters (see head_parameters.hpp for meanings and units), default [range]:
//   grid_spacing 0.26 [0.15, 0.6] cm    head_width 15 [13, 17] cm    head_length 19.6 [17, 22] cm
//   crown_height 13 [11.5, 14.5] cm     jaw_width 11.8 [10, 13.5] cm  chin_size 1 [0.6, 1.4]
//   nose_projection 2.1 [1.4, 3] cm     nose_tip_size 0.8 [0.6, 1.1] cm
//   lip_fullness 1 [0.6, 1.4]           mouth_gap 0.16 [0.08, 0.6] cm
//   brow_ridge 1 [0.5, 1.5]             cheekbone 1 [0.5, 1.5]       ear_length 6.3 [5, 7.5] cm
//   neck_radius 6 [5, 7] cm             shoulder_width 42 [34, 50] cm
//   eye_radius 1.2 [1.05, 1.3] cm       iris_radius 0.6 [0.5, 0.7] cm pupil_radius 0.2 [0.1, 0.35]
//   cm iris_brown 0.75 [0, 1]              skin_tone 0.3 [0, 1]         skin_redness 0.5 [0, 1]
//   albedo_variation 1 [0, 2]           hair_darkness 0.8 [0, 1]     hair_thickness 0.8 [0.1, 1.5]
//   cm hairline_height 11 [9.8, 13] cm     brow_thickness 1 [0.5, 1.5]  stubble 0.35 [0, 1]
// The seed only drives the albedo's blotchiness and the small per-tooth differences: the shape
// is the parameters' alone. The result is deterministic and independent of the thread count.
#include <cstdint>
#include <map>
#include <string>

#include "render/avatar/avatar_mesh.hpp"

namespace lasyn {

// Default values of every parameter, by name.
const std::map<std::string, double>& procedural_head_defaults();

// `overrides` replace defaults by name; an unknown name or an out-of-range value throws
// Error(source, "/avatar/parameters/NAME: ...").
AvatarMesh build_procedural_head(const std::map<std::string, double>& overrides, std::uint64_t seed,
                                 const std::string& source);

}  // namespace lasyn
