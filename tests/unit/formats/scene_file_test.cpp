#include "formats/scene_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/lasyn_program.hpp"

namespace lasyn {
namespace {

using ::testing::HasSubstr;
using testing_support::error_of;
using testing_support::lasyn_source_dir;

SceneDescription parse(const std::string& text) { return parse_scene(text, "s.json", "/scenes"); }

std::string error_for(const std::string& text) {
  return error_of([&] { parse(text); });
}

TEST(SceneFile, TheDefaultSceneFileSaysWhatTheDefaultsAre) {
  // scenes/default.json documents every setting; it must not drift from the built-in defaults
  // that an empty scene gets.
  const SceneDescription file = read_scene(lasyn_source_dir() / "scenes" / "default.json");
  const SceneDescription empty = parse("{}");
  EXPECT_EQ(file.camera.position, empty.camera.position);
  EXPECT_EQ(file.camera.look_at, empty.camera.look_at);
  EXPECT_EQ(file.camera.vertical_fov_deg, empty.camera.vertical_fov_deg);
  ASSERT_EQ(file.lights.size(), 3u);
  ASSERT_EQ(empty.lights.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(file.lights[i].name, empty.lights[i].name);
    EXPECT_EQ(file.lights[i].position, empty.lights[i].position);
    EXPECT_EQ(file.lights[i].look_at, empty.lights[i].look_at);
    EXPECT_EQ(file.lights[i].color, empty.lights[i].color);
    EXPECT_EQ(file.lights[i].intensity, empty.lights[i].intensity);
    EXPECT_EQ(file.lights[i].width, empty.lights[i].width);
  }
  EXPECT_EQ(file.background, empty.background);
  EXPECT_EQ(file.environment, empty.environment);
  EXPECT_EQ(file.avatar.kind, SceneAvatar::Kind::Procedural);
  EXPECT_EQ(file.blinks.mean_interval, empty.blinks.mean_interval);
  EXPECT_EQ(file.blinks.duration, empty.blinks.duration);
  EXPECT_EQ(file.render.width, 640);
  EXPECT_EQ(file.render.height, 480);
  EXPECT_EQ(file.render.spp, empty.render.spp);
  EXPECT_EQ(file.render.indirect_bounces, empty.render.indirect_bounces);
  EXPECT_EQ(file.render.indirect_materials, empty.render.indirect_materials);
  EXPECT_EQ(file.render.fps, empty.render.fps);
  EXPECT_EQ(file.render.crf, empty.render.crf);
  EXPECT_EQ(file.render.preset, empty.render.preset);
}

// The scene file reads marker anchors by name without judging the names (the importer checks
// them against the marker set), so a few names make the case.
TEST(SceneFile, ReadsAMeshAvatarWithPathsBesideTheSceneFile) {
  const SceneDescription scene = parse(R"({"avatar": {"kind": "mesh", "mesh": "heads/a.obj",
      "materials": {"M_Face": "skin"}, "parts": {"M_Teeth": "teeth"}, "blink_left": "l.obj",
      "scale": 2, "markers": {"BROW_L_IN": {"vertex": 7}, "CHIN_L": {"point": [0, -10, 9.5]},
      "CHIN_C": {"point": [0, -10, 9.5]}, "NOSE_L": {"vertex": 7},
      "CHIN_R": {"point": [0, -10, 9.5]}}}})");
  EXPECT_EQ(scene.avatar.kind, SceneAvatar::Kind::Mesh);
  EXPECT_TRUE(scene.avatar.expressions.empty());
  EXPECT_EQ(scene.avatar.mesh, std::filesystem::path("/scenes/heads/a.obj"));
  EXPECT_EQ(scene.avatar.blink_left, std::filesystem::path("/scenes/l.obj"));
  EXPECT_TRUE(scene.avatar.blink_right.empty());
  EXPECT_EQ(scene.avatar.materials.at("M_Face"), "skin");
  EXPECT_EQ(scene.avatar.scale, 2.0);
  ASSERT_EQ(scene.avatar.markers.size(), 5u);
  int by_point = 0;
  for (const MarkerAnchor& anchor : scene.avatar.markers) {
    if (anchor.point) {
      ++by_point;
      EXPECT_EQ(anchor.point->y(), -10.0);
    } else {
      EXPECT_EQ(anchor.vertex.value(), 7);
    }
  }
  EXPECT_EQ(by_point, 3);
}

TEST(SceneFile, ReadsExpressionShapesAndTheRig) {
  const SceneDescription scene = parse(R"({"avatar": {
      "expressions": {"jawOpen": "heads/jawOpen.obj"}, "expression_names": {"JawDrop": "jawOpen"}}})");
  EXPECT_EQ(scene.avatar.expressions.at("jawOpen"),
            std::filesystem::path("/scenes/heads/jawOpen.obj"));
  EXPECT_EQ(scene.avatar.expression_names.at("JawDrop"), "jawOpen");
  const SceneRig rig = parse(R"({"rig": {"kind": "shapes", "l1": 0, "off": ["jawForward"]}})").rig;
  EXPECT_EQ(rig.kind, SceneRig::Kind::Shapes);
  EXPECT_EQ(rig.l1, 0.0);
  EXPECT_EQ(rig.ridge, SceneRig{}.ridge);
  EXPECT_EQ(rig.off, std::vector<std::string>{"jawForward"});
  EXPECT_EQ(error_for(R"({"rig": {"kind": "bones"}})"),
            "s.json: /rig/kind: must be \"auto\", \"markers\" or \"shapes\"");
  EXPECT_EQ(error_for(R"({"rig": {"ridge": -1}})"), "s.json: /rig/ridge: must not be negative");
  EXPECT_EQ(error_for(R"({"avatar": {"expressions": {"jawOpen": 1}}})"),
            "s.json: /avatar/expressions/jawOpen: must be a non-empty string");
}

TEST(SceneFile, ErrorsNameTheFileAndTheField) {
  EXPECT_EQ(error_for(R"({"render": {"spp": 0}})"),
            "s.json: /render/spp: must be between 1 and 65536");
  EXPECT_EQ(error_for(R"({"render": {"indirect_bounces": 17}})"),
            "s.json: /render/indirect_bounces: must be between 0 and 16");
  EXPECT_EQ(error_for(R"({"render": {"indirect_materials": "teeth"}})"),
            "s.json: /render/indirect_materials: must be \"mouth\" or \"all\"");
  EXPECT_EQ(error_for(R"({"render": {"width": 641}})"),
            "s.json: /render/width: must be even (the video's chroma is subsampled by two)");
  EXPECT_EQ(error_for(R"({"camera": {"fov": 20}})"),
            "s.json: /camera/fov: is not a field of a scene");
  EXPECT_EQ(error_for(R"({"lights": [{"name": "k", "position": [1, 2], "look_at": [0, 0, 0]}]})"),
            "s.json: /lights/0/position: has 2 elements, expected 3 (x, y, z)");
  EXPECT_EQ(error_for(R"({"avatar": {"kind": "mesh", "mesh": "a.obj"}})"),
            "s.json: /avatar: a mesh avatar needs \"markers\" binding its markers");
  EXPECT_EQ(error_for(R"({"avatar": {"markers": {"CHIN_C": {"vertex": 1, "point": [0, 0, 0]}}}})"),
            "s.json: /avatar/markers/CHIN_C: needs exactly one of vertex and point");
  EXPECT_EQ(error_for(R"({"blinks": {"enabled": 1}})"),
            "s.json: /blinks/enabled: must be true or false");
  EXPECT_EQ(error_for(R"({"camera": {"look_at": [0, -3, 78]}})"),
            "s.json: /camera: look_at equals position");
  EXPECT_EQ(error_for("{\"render\": "), "s.json: not valid JSON");
  EXPECT_THAT(error_of([] { read_scene("/nonexistent/scene.json"); }),
              HasSubstr("/nonexistent/scene.json"));
}

TEST(SceneFile, IndirectLightDefaultsToOneBounceInTheMouth) {
  const SceneDescription empty = parse("{}");
  EXPECT_EQ(empty.render.indirect_bounces, 1);
  EXPECT_EQ(empty.render.indirect_materials, SceneRender::IndirectMaterials::Mouth);
  const SceneDescription all =
      parse(R"({"render": {"indirect_bounces": 0, "indirect_materials": "all"}})");
  EXPECT_EQ(all.render.indirect_bounces, 0);
  EXPECT_EQ(all.render.indirect_materials, SceneRender::IndirectMaterials::All);
}

TEST(SceneFile, ALightsArrayReplacesTheDefaultRig) {
  const SceneDescription scene =
      parse(R"({"lights": [{"name": "sun", "position": [0, 100, 0], "look_at": [0, 0, 0]}]})");
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_EQ(scene.lights[0].name, "sun");
  EXPECT_EQ(scene.lights[0].intensity, 1.0);
}

}  // namespace
}  // namespace lasyn
