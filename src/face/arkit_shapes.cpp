#include "face/arkit_shapes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "core/error.hpp"

namespace lasyn {
namespace {

using enum ArkitShape;

constexpr std::array<std::string_view, kArkitShapeCount> kNames = {"eyeBlinkLeft",
                                                                   "eyeLookDownLeft",
                                                                   "eyeLookInLeft",
                                                                   "eyeLookOutLeft",
                                                                   "eyeLookUpLeft",
                                                                   "eyeSquintLeft",
                                                                   "eyeWideLeft",
                                                                   "eyeBlinkRight",
                                                                   "eyeLookDownRight",
                                                                   "eyeLookInRight",
                                                                   "eyeLookOutRight",
                                                                   "eyeLookUpRight",
                                                                   "eyeSquintRight",
                                                                   "eyeWideRight",
                                                                   "jawForward",
                                                                   "jawRight",
                                                                   "jawLeft",
                                                                   "jawOpen",
                                                                   "mouthClose",
                                                                   "mouthFunnel",
                                                                   "mouthPucker",
                                                                   "mouthRight",
                                                                   "mouthLeft",
                                                                   "mouthSmileLeft",
                                                                   "mouthSmileRight",
                                                                   "mouthFrownLeft",
                                                                   "mouthFrownRight",
                                                                   "mouthDimpleLeft",
                                                                   "mouthDimpleRight",
                                                                   "mouthStretchLeft",
                                                                   "mouthStretchRight",
                                                                   "mouthRollLower",
                                                                   "mouthRollUpper",
                                                                   "mouthShrugLower",
                                                                   "mouthShrugUpper",
                                                                   "mouthPressLeft",
                                                                   "mouthPressRight",
                                                                   "mouthLowerDownLeft",
                                                                   "mouthLowerDownRight",
                                                                   "mouthUpperUpLeft",
                                                                   "mouthUpperUpRight",
                                                                   "browDownLeft",
                                                                   "browDownRight",
                                                                   "browInnerUp",
                                                                   "browOuterUpLeft",
                                                                   "browOuterUpRight",
                                                                   "cheekPuff",
                                                                   "cheekSquintLeft",
                                                                   "cheekSquintRight",
                                                                   "noseSneerLeft",
                                                                   "noseSneerRight",
                                                                   "tongueOut",
                                                                   "browInnerUpLeft",
                                                                   "browInnerUpRight",
                                                                   "cheekPuffLeft",
                                                                   "cheekPuffRight"};

constexpr std::array<std::pair<ArkitShape, ArkitShape>, 10> kOpposing = {{
    {mouthLeft, mouthRight},
    {jawLeft, jawRight},
    {eyeLookInLeft, eyeLookOutLeft},
    {eyeLookInRight, eyeLookOutRight},
    {eyeLookUpLeft, eyeLookDownLeft},
    {eyeLookUpRight, eyeLookDownRight},
    {eyeBlinkLeft, eyeWideLeft},
    {eyeBlinkRight, eyeWideRight},
    {mouthSmileLeft, mouthFrownLeft},
    {mouthSmileRight, mouthFrownRight},
}};

constexpr bool ends_with(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

std::string lowercase(std::string_view text) {
  std::string result(text);
  std::transform(result.begin(), result.end(), result.begin(), lower);
  return result;
}

// The name lowercased with a `_l`/`_r` suffix spelt out, as the canonical names end.
std::string normalised(std::string_view name) {
  std::string text = lowercase(name);
  if (ends_with(text, "_l")) return text.substr(0, text.size() - 2) + "left";
  if (ends_with(text, "_r")) return text.substr(0, text.size() - 2) + "right";
  return text;
}

// A name's mirror image: its Left and Right swapped.
std::string mirrored_name(std::string_view name) {
  if (ends_with(name, "Left")) return std::string(name.substr(0, name.size() - 4)) + "Right";
  if (ends_with(name, "Right")) return std::string(name.substr(0, name.size() - 5)) + "Left";
  return std::string(name);
}

double combined(std::span<const double> weights, ArkitShape whole, ArkitShape left,
                ArkitShape right) {
  const double value =
      weights[index_of(whole)] + 0.5 * (weights[index_of(left)] + weights[index_of(right)]);
  return std::clamp(value, 0.0, 1.0);
}

}  // namespace

const std::array<ArkitShape, kArkitShapeCount>& arkit_shapes() {
  static const std::array<ArkitShape, kArkitShapeCount> shapes = [] {
    std::array<ArkitShape, kArkitShapeCount> all{};
    for (std::size_t i = 0; i < kArkitShapeCount; ++i) all[i] = static_cast<ArkitShape>(i);
    return all;
  }();
  return shapes;
}

std::string_view shape_name(ArkitShape shape) { return kNames.at(index_of(shape)); }

// Every side-specific name ends in Left or Right, and every centre one in neither.
FaceSide shape_side(ArkitShape shape) {
  const std::string_view name = shape_name(shape);
  if (ends_with(name, "Left")) return FaceSide::Left;
  if (ends_with(name, "Right")) return FaceSide::Right;
  return FaceSide::Centre;
}

std::optional<ArkitShape> mirror_shape(ArkitShape shape) {
  if (shape_side(shape) == FaceSide::Centre) return std::nullopt;
  return canonical_shape(mirrored_name(shape_name(shape)));
}

std::optional<ArkitShape> canonical_shape(std::string_view name) {
  const std::string wanted = normalised(name);
  for (std::size_t i = 0; i < kArkitShapeCount; ++i) {
    if (lowercase(kNames[i]) == wanted) return static_cast<ArkitShape>(i);
  }
  return std::nullopt;
}

const std::array<std::pair<ArkitShape, ArkitShape>, 10>& opposing_shapes() { return kOpposing; }

std::array<double, kArkitCoefficientCount> live_link_coefficients(std::span<const double> weights) {
  if (weights.size() != kArkitShapeCount) {
    throw Error(fmt::format("expected {} canonical shape weights, got {}", kArkitShapeCount,
                            weights.size()));
  }
  std::array<double, kArkitCoefficientCount> coefficients{};
  std::copy_n(weights.begin(), kArkitCoefficientCount, coefficients.begin());
  coefficients[index_of(browInnerUp)] =
      combined(weights, browInnerUp, browInnerUpLeft, browInnerUpRight);
  coefficients[index_of(cheekPuff)] = combined(weights, cheekPuff, cheekPuffLeft, cheekPuffRight);
  return coefficients;
}

}  // namespace lasyn
