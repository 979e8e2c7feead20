// `lasyn render --weights-csv --gltf` on a head with expression shapes: a face sheet whose
// jawOpen shape lowers the chin and lower lip by 3 cm, with smiles besides, performs a jaw
// drop of 1.5 cm. The Live Link Face CSV must show jawOpen near 0.5 from the drop on and near
// 0 before it, the smiles at rest; the glTF, read back by assimp, must hold the shapes as morph
// targets whose animated weights are the CSV's.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "core/files.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"
#include "formats/audio_file.hpp"
#include "formats/live_link_face_csv.hpp"
#include "tests/support/command.hpp"
#include "tests/support/jaw_drop.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using namespace testing_support;

constexpr double kDropSeconds = 1.0, kDrop = 1.5;  // cm

// The face sheet (x -8..8, y -13..11, z 10, 0.5 cm) as an OBJ, each vertex moved by `move`.
template <typename Move>
std::string sheet(Move move) {
  std::string obj;
  const int nx = 33, ny = 49;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector3d p(-8 + 0.5 * i, -13 + 0.5 * j, 10);
      const Eigen::Vector3d q = p + move(p);
      obj += fmt::format("v {} {} {}\n", q.x(), q.y(), q.z());
    }
  }
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i + 1;
      obj += fmt::format("f {} {} {} {}\n", a, a + 1, a + 1 + nx, a + nx);
    }
  }
  return obj;
}

// A smooth step from 0 above y = top to 1 below y = bottom.
double below(double y, double top, double bottom) {
  const double x = std::clamp((top - y) / (top - bottom), 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

class ShapedHeadRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("shaped_head_render");
    const fs::path d = dir_->path();
    write_file(d / "neutral.obj",
               sheet([](const Eigen::Vector3d&) { return Eigen::Vector3d::Zero(); }));
    write_file(d / "jaw.obj", sheet([](const Eigen::Vector3d& p) {
                 return Eigen::Vector3d(0, -2 * kDrop * below(p.y(), -5.8, -6.4), 0);
               }));
    for (const int side : {1, -1}) {
      write_file(d / (side > 0 ? "smile_l.obj" : "smile_r.obj"),
                 sheet([side](const Eigen::Vector3d& p) {
                   const double near =
                       std::exp(-(std::pow(p.x() - 2.5 * side, 2) + std::pow(p.y() + 5.5, 2)) / 2);
                   return Eigen::Vector3d(0.4 * side * near, 0.6 * near, 0);
                 }));
    }
    nlohmann::json markers;
    for (const MarkerInfo& m : marker_set())
      markers[std::string(m.name)] = {{"point", {m.x, m.y, 10}}};
    nlohmann::json scene = {{"blinks", {{"enabled", false}}},
                            {"avatar",
                             {{"kind", "mesh"},
                              {"mesh", "neutral.obj"},
                              {"markers", markers},
                              {"expressions",
                               {{"jawOpen", "jaw.obj"},
                                {"mouthSmile_L", "smile_l.obj"},
                                {"mouthSmile_R", "smile_r.obj"}}}}}};
    write_file(d / "shaped.json", scene.dump());
    scene["rig"] = {{"kind", "markers"}};
    write_file(d / "markers.json", scene.dump());

    write_face_motion(d / "drop.bvh", jaw_drop_motion(kDrop, kDropSeconds));
    Audio audio;
    audio.sample_rate = 16000;
    audio.samples.assign(32000, 0.0f);
    write_wav16(d / "silence.wav", audio);
  }
  static void TearDownTestSuite() { delete dir_; }

  static CommandResult render(const std::string& scene, const std::string& outputs) {
    const fs::path d = dir_->path();
    return run_command(lasyn_command("render --motion " + (d / "drop.bvh").string() + " --audio " +
                                     (d / "silence.wav").string() + " --scene " +
                                     (d / scene).string() + " --fps 25 " + outputs));
  }

  static ScratchDir* dir_;
};
ScratchDir* ShapedHeadRender::dir_ = nullptr;

TEST_F(ShapedHeadRender, WeightsComeOutAsLiveLinkFaceCsvAndAnimatedGltf) {
  const fs::path csv = *dir_ / "weights.csv", glb = *dir_ / "head.glb";
  const CommandResult r =
      render("shaped.json", "--weights-csv " + csv.string() + " --gltf " + glb.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const LiveLinkFaceRecording recording = read_live_link_face_csv(csv);
  ASSERT_EQ(recording.frames.size(), 50u);  // 2 s at 25 fps
  const auto column = [](std::string_view name) {
    return static_cast<std::size_t>(
        std::find(kLiveLinkShapeNames.begin(), kLiveLinkShapeNames.end(), name) -
        kLiveLinkShapeNames.begin());
  };
  const std::size_t jaw = column("JawOpen"), smile = column("MouthSmileLeft");
  for (std::size_t k = 0; k < 50; ++k) {
    const double expected = k >= 25 ? 0.5 : 0.0;
    EXPECT_NEAR(recording.frames[k].shapes[jaw], expected, 0.06) << "frame " << k;
    EXPECT_LT(recording.frames[k].shapes[smile], 0.05) << "frame " << k;
  }

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(glb.string(), 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 1u);
  const aiMesh* mesh = scene->mMeshes[0];
  ASSERT_EQ(mesh->mNumAnimMeshes, 3u);
  int jaw_target = -1;
  for (unsigned t = 0; t < mesh->mNumAnimMeshes; ++t) {
    if (std::string(mesh->mAnimMeshes[t]->mName.C_Str()) == "jawOpen")
      jaw_target = static_cast<int>(t);
  }
  ASSERT_GE(jaw_target, 0);
  ASSERT_EQ(scene->mNumAnimations, 1u);
  ASSERT_EQ(scene->mAnimations[0]->mNumMorphMeshChannels, 1u);
  const aiMeshMorphAnim* morph = scene->mAnimations[0]->mMorphMeshChannels[0];
  ASSERT_EQ(morph->mNumKeys, 50u);
  for (unsigned k = 0; k < morph->mNumKeys; ++k) {
    const aiMeshMorphKey& key = morph->mKeys[k];
    double weight = 0;
    for (unsigned v = 0; v < key.mNumValuesAndWeights; ++v) {
      if (key.mValues[v] == static_cast<unsigned>(jaw_target)) weight = key.mWeights[v];
    }
    EXPECT_NEAR(weight, recording.frames[k].shapes[jaw], 1e-6) << "key " << k;
  }
}

TEST_F(ShapedHeadRender, WeightsNeedTheShapeRig) {
  const fs::path csv = *dir_ / "no.csv";
  expect_one_line_error(render("markers.json", "--weights-csv " + csv.string()),
                        "the head has no expression shapes to weigh");
  EXPECT_FALSE(fs::exists(csv));
}

}  // namespace
}  // namespace lasyn
