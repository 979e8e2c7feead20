#include "face/arkit_shapes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "formats/live_link_face_csv.hpp"
#include "tests/support/ict_facekit_scene.hpp"
#include "tests/support/oracles.hpp"

namespace lasyn {
namespace {

using testing_support::ict_facekit_assets;
using testing_support::shared_assets_missing;

std::string capitalised(std::string_view name) {
  std::string text(name);
  text[0] = static_cast<char>(text[0] - 'a' + 'A');
  return text;
}

// eyeBlinkLeft -> eyeBlink_L; a centre name stays as it is.
std::string suffixed(std::string_view name) {
  const std::string text(name);
  if (text.ends_with("Left")) return text.substr(0, text.size() - 4) + "_L";
  if (text.ends_with("Right")) return text.substr(0, text.size() - 5) + "_R";
  return text;
}

std::string uppercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

TEST(ArkitShapes, FiftySixDistinctNamesTheFirst52InLiveLinkOrder) {
  ASSERT_EQ(arkit_shapes().size(), 56u);
  std::set<std::string_view> names;
  for (const ArkitShape shape : arkit_shapes()) names.insert(shape_name(shape));
  EXPECT_EQ(names.size(), 56u);
  for (std::size_t i = 0; i < kArkitCoefficientCount; ++i) {
    EXPECT_EQ(capitalised(shape_name(arkit_shapes()[i])), kLiveLinkShapeNames[i]) << i;
  }
  EXPECT_EQ(shape_name(ArkitShape::eyeBlinkLeft), "eyeBlinkLeft");
  EXPECT_EQ(shape_name(ArkitShape::tongueOut), "tongueOut");
  EXPECT_EQ(index_of(ArkitShape::tongueOut), 51u);
  EXPECT_EQ(shape_name(ArkitShape::browInnerUpLeft), "browInnerUpLeft");
  EXPECT_EQ(shape_name(ArkitShape::cheekPuffRight), "cheekPuffRight");
}

TEST(ArkitShapes, EverySpellingOfEveryShapeResolves) {
  for (const ArkitShape shape : arkit_shapes()) {
    const std::string name(shape_name(shape));
    for (const std::string& spelling : {name, capitalised(name), suffixed(name), uppercase(name),
                                        uppercase(suffixed(name)), capitalised(suffixed(name))}) {
      const auto found = canonical_shape(spelling);
      ASSERT_TRUE(found.has_value()) << spelling;
      EXPECT_EQ(*found, shape) << spelling;
    }
  }
  EXPECT_EQ(canonical_shape("browInnerUp_L"), ArkitShape::browInnerUpLeft);
  EXPECT_EQ(canonical_shape("cheekPuff_R"), ArkitShape::cheekPuffRight);
  EXPECT_EQ(canonical_shape("EyeBlinkLeft"), ArkitShape::eyeBlinkLeft);
  EXPECT_EQ(canonical_shape("mouthSmile_R"), ArkitShape::mouthSmileRight);
  EXPECT_EQ(canonical_shape("jawleft"), ArkitShape::jawLeft);
}

TEST(ArkitShapes, UnknownNamesDoNotResolve) {
  for (const char* name :
       {"", "_L", "Left", "eyeBlink", "eyeBlinkL", "eyeBlink_", "eyeBlink_C", "tongueOut_L",
        "jawOpen_R", "mouthSmile", "mouthSmile__L", "eyeBlinkLeft ", " eyeBlinkLeft", "eye_Blink_L",
        "browInnerUpBoth", "neutral", "HeadYaw", "mouthSmile_L_R", "mouthSmileLeft_L"}) {
    EXPECT_FALSE(canonical_shape(name).has_value()) << "'" << name << "'";
  }
}

TEST(ArkitShapes, MirrorPartnersAreInvolutionsAcrossSides) {
  int centre = 0;
  for (const ArkitShape shape : arkit_shapes()) {
    const auto mirror = mirror_shape(shape);
    if (shape_side(shape) == FaceSide::Centre) {
      EXPECT_FALSE(mirror.has_value()) << shape_name(shape);
      ++centre;
      continue;
    }
    ASSERT_TRUE(mirror.has_value()) << shape_name(shape);
    EXPECT_NE(shape_side(*mirror), shape_side(shape)) << shape_name(shape);
    EXPECT_NE(shape_side(*mirror), FaceSide::Centre) << shape_name(shape);
    EXPECT_EQ(mirror_shape(*mirror), shape) << shape_name(shape);
  }
  // jawForward, jawOpen, mouthClose, mouthFunnel, mouthPucker, mouthRoll/Shrug Lower/Upper,
  // browInnerUp, cheekPuff, tongueOut.
  EXPECT_EQ(centre, 12);
  EXPECT_EQ(mirror_shape(ArkitShape::eyeBlinkLeft), ArkitShape::eyeBlinkRight);
  EXPECT_EQ(mirror_shape(ArkitShape::jawLeft), ArkitShape::jawRight);
  EXPECT_EQ(mirror_shape(ArkitShape::eyeLookInRight), ArkitShape::eyeLookInLeft);
  EXPECT_EQ(mirror_shape(ArkitShape::cheekPuffLeft), ArkitShape::cheekPuffRight);
  EXPECT_EQ(shape_side(ArkitShape::mouthSmileLeft), FaceSide::Left);
  EXPECT_EQ(shape_side(ArkitShape::jawOpen), FaceSide::Centre);
}

TEST(ArkitShapes, OpposingPairsAreDistinctAndMirrorIntoPairs) {
  std::set<std::pair<ArkitShape, ArkitShape>> pairs(opposing_shapes().begin(),
                                                    opposing_shapes().end());
  EXPECT_EQ(pairs.size(), opposing_shapes().size());
  for (const auto& [a, b] : opposing_shapes()) {
    EXPECT_NE(a, b);
    // The mirror image of an opposing pair is an opposing pair (in either order).
    const ArkitShape ma = mirror_shape(a).value(), mb = mirror_shape(b).value();
    EXPECT_TRUE(pairs.count({ma, mb}) + pairs.count({mb, ma}) == 1)
        << shape_name(a) << " / " << shape_name(b);
  }
  EXPECT_TRUE(pairs.count({ArkitShape::mouthLeft, ArkitShape::mouthRight}));
  EXPECT_TRUE(pairs.count({ArkitShape::mouthSmileLeft, ArkitShape::mouthFrownLeft}));
  EXPECT_TRUE(pairs.count({ArkitShape::eyeLookUpRight, ArkitShape::eyeLookDownRight}));
}

TEST(ArkitShapes, LiveLinkCoefficientsCopyAndCombineTheHalvesByTheirMean) {
  std::vector<double> weights(kArkitShapeCount);
  for (std::size_t i = 0; i < weights.size(); ++i) weights[i] = 0.01 * static_cast<double>(i);
  weights[index_of(ArkitShape::browInnerUp)] = 0.0;
  weights[index_of(ArkitShape::browInnerUpLeft)] = 0.8;
  weights[index_of(ArkitShape::browInnerUpRight)] = 0.2;
  weights[index_of(ArkitShape::cheekPuff)] = 0.5;
  weights[index_of(ArkitShape::cheekPuffLeft)] = 0.9;
  weights[index_of(ArkitShape::cheekPuffRight)] = 0.7;
  const auto coefficients = live_link_coefficients(weights);
  for (std::size_t i = 0; i < kArkitCoefficientCount; ++i) {
    if (i == index_of(ArkitShape::browInnerUp) || i == index_of(ArkitShape::cheekPuff)) continue;
    EXPECT_EQ(coefficients[i], weights[i]) << i;
  }
  EXPECT_DOUBLE_EQ(coefficients[index_of(ArkitShape::browInnerUp)], 0.5);
  EXPECT_DOUBLE_EQ(coefficients[index_of(ArkitShape::cheekPuff)], 1.0);  // 0.5 + 0.8, clamped
  EXPECT_THROW(live_link_coefficients(std::vector<double>(52)), Error);
}

std::vector<Eigen::Vector3d> obj_vertices(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<Eigen::Vector3d> vertices;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.starts_with("v ")) continue;
    std::istringstream values(line.substr(2));
    Eigen::Vector3d v;
    values >> v.x() >> v.y() >> v.z();
    vertices.push_back(v);
  }
  return vertices;
}

TEST(ArkitShapes, IctFaceKitNamesAllResolve) {
  const auto list = ict_facekit_assets() / "vertex_indices.json";
  if (shared_assets_missing({list})) return;
  std::ifstream in(list);
  const auto expressions = nlohmann::json::parse(in).at("expressions");
  ASSERT_EQ(expressions.size(), 53u);
  std::set<ArkitShape> found;
  for (const auto& name : expressions) {
    const auto shape = canonical_shape(name.get<std::string>());
    ASSERT_TRUE(shape.has_value()) << name;
    found.insert(*shape);
  }
  EXPECT_EQ(found.size(), 53u);
  // The kit has every shape but tongueOut and ARKit's unsplit browInnerUp and cheekPuff.
  EXPECT_FALSE(found.count(ArkitShape::tongueOut));
  EXPECT_FALSE(found.count(ArkitShape::browInnerUp));
  EXPECT_FALSE(found.count(ArkitShape::cheekPuff));
}

// ICT's _L is the subject's left, +x as in lasyn's head frame: the smile's most moved vertices
// lie at x > 0 and move further to +x (and up); mouthSmile_R mirrors it.
TEST(ArkitShapes, IctFaceKitLeftIsPlusX) {
  const auto dir = ict_facekit_assets();
  const auto neutral_file = dir / "generic_neutral_mesh.obj";
  if (shared_assets_missing({neutral_file, dir / "mouthSmile_L.obj", dir / "mouthSmile_R.obj"}))
    return;
  const auto neutral = obj_vertices(neutral_file);
  for (const auto& [file, sign] :
       {std::pair{"mouthSmile_L.obj", 1.0}, std::pair{"mouthSmile_R.obj", -1.0}}) {
    const auto smile = obj_vertices(dir / file);
    ASSERT_EQ(smile.size(), neutral.size());
    double weight = 0, x = 0, dx = 0, dy = 0;
    for (std::size_t i = 0; i < neutral.size(); ++i) {
      const Eigen::Vector3d d = smile[i] - neutral[i];
      const double w = d.squaredNorm();  // weighted by how far each vertex moves
      weight += w;
      x += w * neutral[i].x();
      dx += w * d.x();
      dy += w * d.y();
    }
    EXPECT_GT(sign * x / weight, 1.5) << file;   // cm: the corner's side
    EXPECT_GT(sign * dx / weight, 0.3) << file;  // outwards
    EXPECT_GT(dy / weight, 0.3) << file;         // up
  }
}

}  // namespace
}  // namespace lasyn
