#pragma once

// What each part of the procedural skin is: materials per triangle, rig parts, head weights,
// jaw shares and albedo per vertex.
//
// Regions come from the shape field's own features: the lip tubes give the vermilion (and
// the slit's walls in front of the cavity), the cavity the mouth's inside, the hairline the
// hair cap (Hair where the hair colour is complete, 0.35 cm past the hairline), a neckline the
// garment. head_weight = smoothstep from y = -19 (0) to y = -9 (1); below 0.5 the part is Body.
// The face (Face) is the front inside the ellipse (x/7)^2 + ((y+2)/13.5)^2 < 1 below the
// hairline, the chin's underside and the lips' inner walls; the cavity's deeper wall follows
// the upper jaw (Skull) above the lip line and the mandible (Jaw) below; the rest is Skull.
// The jaw's share of the face: 1 on the lower lip and the chin (|x| below 1.2 cm at the lip
// line, widening to 2.8 cm at the chin), fading over 1.2 cm towards the corners and the jaw's
// angles, over 0.06 cm across the stomion (inside the slit between the lips) and from y = -10
// to -12 down the throat; 0 elsewhere and off the face.
// Albedo: a linear-RGB skin tone from skin_tone, multiplied by seeded low-frequency noise
// (random plane waves of 2-7 cm wavelength), reddened on the cheeks, nose and ears, darkened
// around the eyes, lightened on the forehead, shadowed by stubble on the beard area; then the
// vermilion, the eyebrows (a soft band along y = 5.6 - 0.16 (|x| - 3.5)^2, Skin material), the
// hair and the garment blend in over a few millimetres, so colour borders are smooth per vertex
// rather than following triangle edges; only the shading model changes per triangle.
#include <cstdint>

#include "render/avatar/avatar_mesh.hpp"
#include "render/avatar/head_parameters.hpp"
#include "render/avatar/head_shape_field.hpp"

namespace lasyn {

// Fills albedo, parts, head_weight, jaw_share (per vertex) and materials (per triangle) of
// `mesh`, whose positions and triangles are the skin alone.
void paint_skin(AvatarMesh& mesh, const HeadShapeField& field, const HeadParameters& p,
                std::uint64_t seed);

}  // namespace lasyn
