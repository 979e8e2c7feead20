#pragma once

// The procedural head's separate closed meshes: eyeballs, teeth, gums and tongue, each with
// its material, rig part and per-vertex albedo, ready to be appended to the skin.
//
// Eyeballs: spheres of eye_radius around eye_centre() with their pole on +z (looking forward),
// rings crowded at the pupil and iris edges so that per-vertex albedo draws them sharply, and
// a corneal bulge of kCorneaBulge over the iris. Teeth: rounded blocks along the dental arch
// z = front - 0.55 x^2 (six a side per row, incisors to first molar); the upper row's incisal
// edge 2 mm below the lip line, the lower row 6 mm further back with its edge 2.5 mm above
// the upper's (overbite), so the parted lips at rest hide both and an open mouth shows the
// upper row under the upper lip. Gums: tubes along the arch over the crowns' cervical third.
// Tongue: a flattened ellipsoid inside the lower arch, tip behind the lower incisors and
// below their edge, bending up toward the back; rigid with the jaw (see tongue()). All lie
// inside the mouth cavity of head_shape_field.hpp.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "render/avatar/avatar_mesh.hpp"
#include "render/avatar/head_parameters.hpp"

namespace lasyn {

struct PartMesh {
  std::vector<Eigen::Vector3f> positions, albedo;
  std::vector<Eigen::Vector3i> triangles;
  Material material;
  RigPart part;
};

PartMesh make_eyeball(const HeadParameters& p, int side, std::uint64_t seed);
std::vector<PartMesh> make_mouth_parts(std::uint64_t seed);

}  // namespace lasyn
