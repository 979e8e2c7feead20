#pragma once

// Expression shapes named the ARKit way: the vocabulary in which avatars' morph targets, the
// ICT FaceKit head and Live Link Face recordings name what a face does.
//
// The canonical set is ARKit's 52 blendshapes in ARKit's own spelling, in the column order of
// Live Link Face's CSV (formats/live_link_face_csv.hpp; indices 0..51), then the four halves
// that ICT FaceKit and some exports split ARKit's browInnerUp and cheekPuff into (52..55).
//
// Left and Right are the subject's own left and right, in ARKit as in the ICT FaceKit, whose
// `_L` shapes move the subject's left side: in the kit's meshes (y up, the face looking along
// +z) mouthSmile_L moves the vertices at x > 0 (their mean x +2.3 cm) outwards, towards +x,
// which is the subject's left, as it is in lasyn's head frame (face/marker_set.hpp);
// mouthSmile_R is its mirror image in x. The arkit_shapes test checks this on the kit's files.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <utility>

namespace lasyn {

enum class ArkitShape : std::uint8_t {
  eyeBlinkLeft,
  eyeLookDownLeft,
  eyeLookInLeft,
  eyeLookOutLeft,
  eyeLookUpLeft,
  eyeSquintLeft,
  eyeWideLeft,
  eyeBlinkRight,
  eyeLookDownRight,
  eyeLookInRight,
  eyeLookOutRight,
  eyeLookUpRight,
  eyeSquintRight,
  eyeWideRight,
  jawForward,
  jawRight,
  jawLeft,
  jawOpen,
  mouthClose,
  mouthFunnel,
  mouthPucker,
  mouthRight,
  mouthLeft,
  mouthSmileLeft,
  mouthSmileRight,
  mouthFrownLeft,
  mouthFrownRight,
  mouthDimpleLeft,
  mouthDimpleRight,
  mouthStretchLeft,
  mouthStretchRight,
  mouthRollLower,
  mouthRollUpper,
  mouthShrugLower,
  mouthShrugUpper,
  mouthPressLeft,
  mouthPressRight,
  mouthLowerDownLeft,
  mouthLowerDownRight,
  mouthUpperUpLeft,
  mouthUpperUpRight,
  browDownLeft,
  browDownRight,
  browInnerUp,
  browOuterUpLeft,
  browOuterUpRight,
  cheekPuff,
  cheekSquintLeft,
  cheekSquintRight,
  noseSneerLeft,
  noseSneerRight,
  tongueOut,
  // The split halves, which ARKit does not have.
  browInnerUpLeft,
  browInnerUpRight,
  cheekPuffLeft,
  cheekPuffRight
};

inline constexpr std::size_t kArkitShapeCount = 56;
inline constexpr std::size_t kArkitCoefficientCount = 52;  // ARKit's own, and Live Link's

constexpr std::size_t index_of(ArkitShape shape) { return static_cast<std::size_t>(shape); }

// The side of the face a shape acts on or moves towards (jawLeft moves the jaw to the left).
enum class FaceSide { Left, Right, Centre };

// All 56, in canonical order.
const std::array<ArkitShape, kArkitShapeCount>& arkit_shapes();

std::string_view shape_name(ArkitShape shape);  // "eyeBlinkLeft", "browInnerUpLeft"
FaceSide shape_side(ArkitShape shape);
// The shape a left-right mirror of the face turns it into (eyeBlinkLeft <-> eyeBlinkRight,
// jawLeft <-> jawRight); nullopt for a centre shape, which a mirror leaves as it is.
std::optional<ArkitShape> mirror_shape(ArkitShape shape);

// The shape a name means, or nullopt. Case-insensitive, in any of these spellings: ARKit's
// (eyeBlinkLeft), Live Link Face's capitalised one (EyeBlinkLeft), and the `_L`/`_R` suffix
// of ICT FaceKit and others (eyeBlink_L, mouthSmile_R, browInnerUp_L, cheekPuff_R).
std::optional<ArkitShape> canonical_shape(std::string_view name);

// Pairs that move the same part in opposite directions, so a face cannot show both at once and
// a solver should not use both: mouthLeft/mouthRight, jawLeft/jawRight; per eye, eyeLookIn vs
// eyeLookOut, eyeLookUp vs eyeLookDown and eyeBlink vs eyeWide (the upper lid down vs up); per
// side, mouthSmile vs mouthFrown (the mouth corner up vs down). Brows are not paired: the inner
// brow raised and the brows drawn down together (FACS AU 1 + 4) is the common sad brow.
const std::array<std::pair<ArkitShape, ArkitShape>, 10>& opposing_shapes();

// Canonical weights (one per canonical shape) as ARKit's 52 coefficients in Live Link order.
// browInnerUp and cheekPuff are the whole shape's weight plus the mean of its two halves,
// clamped to [0, 1]: the halves move disjoint, mirror-image regions, so the whole shape's
// weight that best reproduces (least squares) halves at weights l and r is (l + r) / 2. Max
// would turn one raised inner brow into both raised as far. Throws Error unless
// `weights` holds kArkitShapeCount values.
std::array<double, kArkitCoefficientCount> live_link_coefficients(std::span<const double> weights);

}  // namespace lasyn
