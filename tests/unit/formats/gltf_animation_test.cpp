#include "formats/gltf_animation.hpp"

#include <assimp/anim.h>
#include <assimp/mesh.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using nlohmann::json;
using testing_support::error_of;
using testing_support::ScratchDir;

// A 5 x 4 grid of vertices in centimetres (a patch of face), three expression shapes, and a
// head that nods and turns over `frames` frames at 25 fps, pivoting 9 cm behind the patch.
GltfAnimation test_animation(std::size_t frames = 12, bool attributes = true) {
  Rng rng(11);
  GltfAnimation animation;
  animation.scale = 0.01;
  animation.frame_rate = 25;
  animation.pivot = {0.5, -1.0, -9.0};
  constexpr int kColumns = 5, kRows = 4;
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kColumns; ++c) {
      animation.mesh.positions.emplace_back(2.0f * static_cast<float>(c) - 4.0f,
                                            2.0f * static_cast<float>(r) - 3.0f,
                                            static_cast<float>(rng.uniform(8.0, 10.0)));
      if (attributes) {
        animation.mesh.normals.emplace_back(0.1f, 0.0f, 2.0f);  // not unit: the writer normalises
        animation.mesh.colours.emplace_back(0.8f, static_cast<float>(rng.uniform()), 0.6f);
      }
    }
  }
  for (std::uint32_t r = 0; r + 1 < kRows; ++r) {
    for (std::uint32_t c = 0; c + 1 < kColumns; ++c) {
      const std::uint32_t a = r * kColumns + c, b = a + 1, d = a + kColumns, e = d + 1;
      animation.mesh.triangles.push_back({a, b, e});
      animation.mesh.triangles.push_back({a, e, d});
    }
  }
  for (const char* name : {"jawOpen", "mouthSmileLeft", "browInnerUp"}) {
    GltfMorphTarget target{name, {}};
    for (std::size_t v = 0; v < animation.mesh.positions.size(); ++v) {
      target.position_deltas.emplace_back(static_cast<float>(rng.uniform(-1, 1)),
                                          static_cast<float>(rng.uniform(-1, 1)),
                                          static_cast<float>(rng.uniform(-0.5, 0.5)));
    }
    animation.targets.push_back(target);
  }
  for (std::size_t f = 0; f < frames; ++f) {
    GltfPoseFrame frame;
    for (std::size_t t = 0; t < animation.targets.size(); ++t) {
      frame.weights.push_back(static_cast<float>(rng.uniform()));
    }
    const double angle = 0.05 * static_cast<double>(f);
    Eigen::Quaterniond q(Eigen::AngleAxisd(angle, Eigen::Vector3d(0.3, 1.0, 0.2).normalized()));
    // Every other quaternion on the far hemisphere: the same rotation, which the writer flips.
    if (f % 2 == 1) q.coeffs() = -q.coeffs();
    frame.rotation = q;
    frame.translation = {0.1 * static_cast<double>(f), 0.0, -0.05 * static_cast<double>(f)};
    animation.frames.push_back(frame);
  }
  return animation;
}

std::uint32_t u32_at(const std::string& bytes, std::size_t offset) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + offset, 4);
  return value;
}

struct Glb {
  json document;
  std::string bin;
};

// The glb's two chunks, checking the container's layout on the way.
Glb parse_glb(const std::string& bytes) {
  EXPECT_EQ(u32_at(bytes, 0), 0x46546C67u);  // "glTF"
  EXPECT_EQ(u32_at(bytes, 4), 2u);
  EXPECT_EQ(u32_at(bytes, 8), bytes.size());
  const std::uint32_t json_length = u32_at(bytes, 12);
  EXPECT_EQ(u32_at(bytes, 16), 0x4E4F534Au);  // "JSON"
  EXPECT_EQ(json_length % 4, 0u);
  const std::size_t bin_header = 20 + json_length;
  EXPECT_EQ(u32_at(bytes, bin_header + 4), 0x004E4942u);  // "BIN\0"
  const std::uint32_t bin_length = u32_at(bytes, bin_header);
  EXPECT_EQ(bin_length % 4, 0u);
  EXPECT_EQ(bin_header + 8 + bin_length, bytes.size());
  return {json::parse(bytes.substr(20, json_length)), bytes.substr(bin_header + 8, bin_length)};
}

template <typename T>
std::vector<T> accessor_values(const Glb& glb, int index, std::size_t components) {
  const json& accessor = glb.document["accessors"][index];
  const json& view = glb.document["bufferViews"][accessor["bufferView"].get<int>()];
  const std::size_t offset = view["byteOffset"], length = view["byteLength"];
  const std::size_t count = accessor["count"];
  EXPECT_EQ(length, count * components * sizeof(T));
  EXPECT_EQ(offset % 4, 0u);
  EXPECT_LE(offset + length, glb.bin.size());
  std::vector<T> values(count * components);
  std::memcpy(values.data(), glb.bin.data() + offset, length);
  return values;
}

// min and max must be the accessor's exact per-component bounds.
void expect_bounds(const Glb& glb, int index, std::size_t components) {
  const std::vector<float> values = accessor_values<float>(glb, index, components);
  const json& accessor = glb.document["accessors"][index];
  for (std::size_t c = 0; c < components; ++c) {
    float low = values[c], high = values[c];
    for (std::size_t i = c; i < values.size(); i += components) {
      low = std::min(low, values[i]);
      high = std::max(high, values[i]);
    }
    EXPECT_EQ(accessor["min"][c].get<float>(), low) << index << " " << c;
    EXPECT_EQ(accessor["max"][c].get<float>(), high) << index << " " << c;
  }
}

Eigen::Vector3f scaled(const Eigen::Vector3f& v, double scale) {
  return v * static_cast<float>(scale);
}

TEST(GltfAnimation, GlbLayoutAccessorsAndBounds) {
  const GltfAnimation animation = test_animation();
  const Glb glb = parse_glb(format_gltf_animation(animation));
  const json& doc = glb.document;
  EXPECT_EQ(doc["asset"]["version"], "2.0");
  EXPECT_EQ(doc["buffers"][0]["byteLength"].get<std::size_t>(), glb.bin.size());
  ASSERT_EQ(doc["meshes"].size(), 1u);
  const json& mesh = doc["meshes"][0];
  ASSERT_EQ(mesh["primitives"].size(), 1u);
  const json& primitive = mesh["primitives"][0];
  EXPECT_EQ(primitive["mode"], 4);
  const std::size_t vertices = animation.mesh.positions.size();
  const int position = primitive["attributes"]["POSITION"];
  EXPECT_EQ(doc["accessors"][position]["count"].get<std::size_t>(), vertices);
  expect_bounds(glb, position, 3);
  const auto positions = accessor_values<float>(glb, position, 3);
  for (std::size_t v = 0; v < vertices; ++v) {
    const Eigen::Vector3f expected = scaled(animation.mesh.positions[v], animation.scale);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(positions[3 * v + c], expected[c]);
  }
  const auto normals = accessor_values<float>(glb, primitive["attributes"]["NORMAL"], 3);
  EXPECT_NEAR(std::hypot(normals[0], normals[1], normals[2]), 1.0, 1e-6);
  EXPECT_NEAR(normals[0] / normals[2], 0.05, 1e-6);
  const auto colours = accessor_values<float>(glb, primitive["attributes"]["COLOR_0"], 3);
  EXPECT_EQ(colours[4], animation.mesh.colours[1][1]);
  const auto indices = accessor_values<std::uint32_t>(glb, primitive["indices"], 1);
  ASSERT_EQ(indices.size(), 3 * animation.mesh.triangles.size());
  EXPECT_EQ(indices[3 * 5 + 2], animation.mesh.triangles[5][2]);
  EXPECT_EQ(doc["accessors"][primitive["indices"].get<int>()]["componentType"], 5125);

  ASSERT_EQ(primitive["targets"].size(), 3u);
  EXPECT_EQ(mesh["extras"]["targetNames"],
            json::array({"jawOpen", "mouthSmileLeft", "browInnerUp"}));
  EXPECT_EQ(mesh["weights"], json::array({0.0, 0.0, 0.0}));
  for (std::size_t t = 0; t < 3; ++t) {
    const int target = primitive["targets"][t]["POSITION"];
    EXPECT_EQ(doc["accessors"][target]["count"].get<std::size_t>(), vertices);
    expect_bounds(glb, target, 3);
    const auto deltas = accessor_values<float>(glb, target, 3);
    const Eigen::Vector3f expected = scaled(animation.targets[t].position_deltas[7], 0.01);
    EXPECT_EQ(deltas[21 + 1], expected[1]);
  }
  for (const json& view : doc["bufferViews"]) {
    EXPECT_EQ(view["byteOffset"].get<std::size_t>() % 4, 0u);
  }
  std::printf("glb of %zu vertices, %zu triangles, 3 targets, 12 frames: %zu bytes\n", vertices,
              animation.mesh.triangles.size(), format_gltf_animation(animation).size());
}

TEST(GltfAnimation, NodesPutThePivotInTheParent) {
  const GltfAnimation animation = test_animation();
  const json doc = parse_glb(format_gltf_animation(animation)).document;
  EXPECT_EQ(doc["scenes"][0]["nodes"], json::array({0}));
  const json& head = doc["nodes"][0];
  const json& face = doc["nodes"][1];
  EXPECT_EQ(head["children"], json::array({1}));
  EXPECT_EQ(face["mesh"], 0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(head["translation"][c].get<float>(), static_cast<float>(0.01 * animation.pivot[c]));
    EXPECT_EQ(face["translation"][c].get<float>(), static_cast<float>(-0.01 * animation.pivot[c]));
  }
}

TEST(GltfAnimation, ChannelsHoldTimesWeightsRotationsAndTranslations) {
  const GltfAnimation animation = test_animation();
  const Glb glb = parse_glb(format_gltf_animation(animation));
  const json& anim = glb.document["animations"][0];
  EXPECT_EQ(anim["name"], "laugh");
  ASSERT_EQ(anim["channels"].size(), 3u);
  const std::size_t frames = animation.frames.size();
  std::map<std::string, json> sampler_of;
  for (const json& channel : anim["channels"]) {
    const json& sampler = anim["samplers"][channel["sampler"].get<int>()];
    EXPECT_EQ(sampler["interpolation"], "LINEAR");
    sampler_of[channel["target"]["path"]] = sampler;
    EXPECT_EQ(channel["target"]["node"], channel["target"]["path"] == "weights" ? 1 : 0);
  }
  const int input = sampler_of["weights"]["input"];
  const auto times = accessor_values<float>(glb, input, 1);
  ASSERT_EQ(times.size(), frames);
  for (std::size_t f = 0; f < frames; ++f) {
    EXPECT_EQ(times[f], static_cast<float>(static_cast<double>(f) / 25.0));
  }
  expect_bounds(glb, input, 1);
  EXPECT_EQ(glb.document["accessors"][input]["max"][0].get<float>(), 11.0f / 25.0f);

  const auto weights = accessor_values<float>(glb, sampler_of["weights"]["output"], 1);
  ASSERT_EQ(weights.size(), frames * 3);
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t t = 0; t < 3; ++t)
      EXPECT_EQ(weights[3 * f + t], animation.frames[f].weights[t]);
  }
  const auto rotations = accessor_values<float>(glb, sampler_of["rotation"]["output"], 4);
  const auto translations = accessor_values<float>(glb, sampler_of["translation"]["output"], 3);
  for (std::size_t f = 0; f < frames; ++f) {
    const Eigen::Vector4f q(rotations[4 * f], rotations[4 * f + 1], rotations[4 * f + 2],
                            rotations[4 * f + 3]);
    EXPECT_NEAR(q.norm(), 1.0, 1e-6);
    const Eigen::Vector4f given = animation.frames[f].rotation.coeffs().cast<float>();
    EXPECT_NEAR(std::abs(q.dot(given)), 1.0, 1e-6) << f;  // the same rotation
    EXPECT_GT(q.w(), 0.0f) << f;  // on the hemisphere of the identity, like its neighbours
    const Eigen::Vector3d at = 0.01 * (animation.pivot + animation.frames[f].translation);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(translations[3 * f + c], static_cast<float>(at[c]));
  }
}

TEST(GltfAnimation, NoTargetsNoWeightsChannel) {
  GltfAnimation animation = test_animation(3, false);
  animation.targets.clear();
  for (auto& frame : animation.frames) frame.weights.clear();
  const json doc = parse_glb(format_gltf_animation(animation)).document;
  EXPECT_FALSE(doc["meshes"][0]["primitives"][0].contains("targets"));
  EXPECT_FALSE(doc["meshes"][0].contains("extras"));
  EXPECT_EQ(doc["animations"][0]["channels"].size(), 2u);
  EXPECT_FALSE(doc["meshes"][0]["primitives"][0]["attributes"].contains("NORMAL"));
}

// assimp 5.2.5 reads the targets as aiAnimMeshes of absolute positions named from
// extras.targetNames, and the animation's keys.
TEST(GltfAnimation, AssimpReadsTargetsAsBasePlusDeltaAndTheKeys) {
  ScratchDir dir("gltf_animation_assimp");
  const GltfAnimation animation = test_animation();
  const auto path = dir / "head.glb";
  write_gltf_animation(path, animation);
  EXPECT_EQ(dir.entries(), 1u);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 1u);
  const aiMesh* mesh = scene->mMeshes[0];
  ASSERT_EQ(mesh->mNumVertices, animation.mesh.positions.size());
  ASSERT_EQ(mesh->mNumAnimMeshes, 3u);
  double worst = 0;
  for (unsigned t = 0; t < 3; ++t) {
    const aiAnimMesh* target = mesh->mAnimMeshes[t];
    EXPECT_EQ(std::string(target->mName.C_Str()), animation.targets[t].name);
    ASSERT_EQ(target->mNumVertices, mesh->mNumVertices);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const Eigen::Vector3f expected = scaled(animation.mesh.positions[v], 0.01) +
                                       scaled(animation.targets[t].position_deltas[v], 0.01);
      const aiVector3D& got = target->mVertices[v];
      worst = std::max<double>(worst, (Eigen::Vector3f(got.x, got.y, got.z) - expected).norm());
    }
  }
  EXPECT_LT(worst, 1e-7);  // metres: float rounding of base + delta
  ASSERT_EQ(scene->mNumAnimations, 1u);
  const aiAnimation* anim = scene->mAnimations[0];
  ASSERT_EQ(anim->mNumChannels, 1u);
  const aiNodeAnim* head = anim->mChannels[0];
  EXPECT_EQ(std::string(head->mNodeName.C_Str()), "head");
  ASSERT_EQ(head->mNumRotationKeys, animation.frames.size());
  ASSERT_EQ(head->mNumPositionKeys, animation.frames.size());
  const double ticks = anim->mTicksPerSecond > 0 ? anim->mTicksPerSecond : 1.0;
  for (unsigned k = 0; k < head->mNumRotationKeys; ++k) {
    EXPECT_NEAR(head->mRotationKeys[k].mTime / ticks, k / 25.0, 1e-6);
    const aiQuaternion& q = head->mRotationKeys[k].mValue;
    const Eigen::Quaterniond& given = animation.frames[k].rotation;
    EXPECT_NEAR(std::abs(q.w * given.w() + q.x * given.x() + q.y * given.y() + q.z * given.z()),
                1.0, 1e-6);
    const Eigen::Vector3d at = 0.01 * (animation.pivot + animation.frames[k].translation);
    EXPECT_NEAR(head->mPositionKeys[k].mValue.y, at.y(), 1e-7);
  }
  ASSERT_EQ(anim->mNumMorphMeshChannels, 1u);
  const aiMeshMorphAnim* morph = anim->mMorphMeshChannels[0];
  ASSERT_EQ(morph->mNumKeys, animation.frames.size());
  for (unsigned k = 0; k < morph->mNumKeys; ++k) {
    ASSERT_EQ(morph->mKeys[k].mNumValuesAndWeights, 3u);
    for (unsigned t = 0; t < 3; ++t) {
      EXPECT_EQ(morph->mKeys[k].mValues[t], t);
      EXPECT_NEAR(morph->mKeys[k].mWeights[t], animation.frames[k].weights[t], 1e-7);
    }
  }
  std::printf("assimp: %u anim meshes, worst |base + delta - target| %.2e m, %f ticks/s\n",
              mesh->mNumAnimMeshes, worst, anim->mTicksPerSecond);
}

TEST(GltfAnimation, BadInputIsRefusedNamingTheFile) {
  ScratchDir dir("gltf_animation_refused");
  const auto path = dir / "head.glb";
  const std::string file = path.string();
  auto refused = [&](auto change) {
    GltfAnimation animation = test_animation(4);
    change(animation);
    return error_of([&] { write_gltf_animation(path, animation); });
  };
  EXPECT_EQ(refused([](GltfAnimation& a) { a.mesh.triangles[3][1] = 20; }),
            file + ": triangle 3 names vertex 20 of 20");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.targets[2].name = "jawOpen"; }),
            file + ": morph target 'jawOpen' twice");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.targets[1].position_deltas.pop_back(); }),
            file + ": morph target 'mouthSmileLeft' delta: 19 values for 20 vertices");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.frames[2].weights.push_back(0.5f); }),
            file + ": frame 2: 4 weights for 3 morph targets");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.frames[1].weights[0] = NAN; }),
            file + ": frame 1: a weight is not finite");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.frames[3].rotation.coeffs().setZero(); }),
            file + ": frame 3: the rotation is not a finite, non-zero quaternion");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.mesh.normals[4].setZero(); }),
            file + ": normal 4 is zero");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.mesh.colours[2][0] = 1.5f; }),
            file + ": colour 2 is outside 0..1");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.frame_rate = 0; }),
            file + ": frame rate 0 is not positive");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.frames.clear(); }), file + ": no frames");
  EXPECT_EQ(refused([](GltfAnimation& a) { a.mesh.positions[0].x() = INFINITY; }),
            file + ": position 0 is not finite");
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(GltfAnimation, SameInputSameBytes) {
  EXPECT_EQ(format_gltf_animation(test_animation()), format_gltf_animation(test_animation()));
}

}  // namespace
}  // namespace lasyn
