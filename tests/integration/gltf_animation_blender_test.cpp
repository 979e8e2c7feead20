// Oracle test: Blender (Debian's, headless) imports the animated glTF that lasyn writes, and at
// chosen frames its shape keys and the face object's world matrix must be the weights and the
// head pose that were written.
//
// What Blender 3.4's importer does with it: each glTF node becomes an object (the pose node an
// empty, the mesh node a mesh object parented to it), glTF's y-up axes become Blender's z-up
// ones ((x, y, z) -> (x, -z, y)), the targets become shape keys named from
// mesh.extras.targetNames, and the first animation becomes the objects' active actions with
// LINEAR keyframes. It puts a key at time t on frame t * scene.render.fps, the scene's
// whole-number rate as it is when importing (fps_base is ignored), with no offset: glTF's
// frame f at R fps is Blender's frame f exactly only when the scene runs at R; Blender's
// factory default is 24 fps, where glTF's frame f falls on Blender's frame f * 24 / R. Between
// keys Blender interpolates each quaternion component linearly and normalises (the glTF spec
// says slerp; the two agree at the midpoint and differ by ~1e-6 rad at 3 degrees per frame).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "formats/gltf_animation.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::run_command;
using testing_support::ScratchDir;
using testing_support::shell_quoted;

constexpr double kRate = 25.0;

// Imports argv[0] into a scene at argv[1] fps (0: Blender's default), samples the frames of
// argv[2] (a JSON list of Blender frame numbers, fractions as subframes) and writes argv[3].
constexpr const char* kScript = R"PY(
import bpy, json, math, sys
path, fps, frames, out = sys.argv[sys.argv.index("--") + 1:]
scene = bpy.context.scene
if int(fps) > 0:
    scene.render.fps = int(fps)
    scene.render.fps_base = 1.0
# SMOOTH: the default, NORMALS, uses numpy.bool, which Debian 12's numpy 1.24 no longer has.
bpy.ops.import_scene.gltf(filepath=path, import_shading="SMOOTH")
face = bpy.data.objects["face"]
samples = []
for frame in json.loads(frames):
    whole = math.floor(frame)
    scene.frame_set(whole, subframe=frame - whole)
    samples.append({
        "frame": frame,
        "keys": {k.name: k.value for k in face.data.shape_keys.key_blocks if k.name != "Basis"},
        "matrix": [list(row) for row in face.matrix_world],
    })
json.dump({"fps": scene.render.fps, "parent": face.parent.name if face.parent else None,
           "samples": samples}, open(out, "w"))
)PY";

GltfAnimation test_animation() {
  Rng rng(5);
  GltfAnimation animation;
  animation.scale = 0.01;  // centimetres
  animation.frame_rate = kRate;
  animation.pivot = {0.0, -2.0, -8.0};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      animation.mesh.positions.emplace_back(3.0f * static_cast<float>(c - 1),
                                            3.0f * static_cast<float>(r - 1), 9.0f);
    }
  }
  for (std::uint32_t r = 0; r < 2; ++r) {
    for (std::uint32_t c = 0; c < 2; ++c) {
      const std::uint32_t a = 3 * r + c;
      animation.mesh.triangles.push_back({a, a + 1, a + 4});
      animation.mesh.triangles.push_back({a, a + 4, a + 3});
    }
  }
  for (const char* name : {"jawOpen", "mouthSmileLeft", "eyeBlinkRight"}) {
    GltfMorphTarget target{name, {}};
    for (std::size_t v = 0; v < animation.mesh.positions.size(); ++v) {
      target.position_deltas.emplace_back(static_cast<float>(rng.uniform(-1, 1)),
                                          static_cast<float>(rng.uniform(-1, 1)),
                                          static_cast<float>(rng.uniform(-1, 1)));
    }
    animation.targets.push_back(target);
  }
  // A head that turns, nods and tilts by up to ~20 degrees, 3 degrees a frame, and drifts.
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int f = 0; f < 12; ++f) {
    GltfPoseFrame frame;
    for (int t = 0; t < 3; ++t) frame.weights.push_back(static_cast<float>(rng.uniform()));
    const Eigen::Vector3d axis(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (f > 0) q = Eigen::AngleAxisd(3.0 * M_PI / 180.0, axis.normalized()) * q;
    frame.rotation = q;
    frame.translation = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    animation.frames.push_back(frame);
  }
  return animation;
}

struct Pose {
  std::vector<double> weights;
  Eigen::Matrix4d world;  // glTF's axes
};

// The animation at `frame` (a fraction between keys), as the glTF spec interpolates it:
// weights and translation linearly, the rotation by slerp; clamped at both ends.
Pose pose_at(const GltfAnimation& animation, double frame) {
  const double last = static_cast<double>(animation.frames.size() - 1);
  frame = std::clamp(frame, 0.0, last);
  const auto k = static_cast<std::size_t>(std::min(std::floor(frame), last - 1));
  const double u = frame - static_cast<double>(k);
  const GltfPoseFrame& a = animation.frames[k];
  const GltfPoseFrame& b = animation.frames[k + 1];
  Pose pose;
  for (std::size_t t = 0; t < a.weights.size(); ++t) {
    pose.weights.push_back((1 - u) * a.weights[t] + u * b.weights[t]);
  }
  const Eigen::Matrix3d rotation = a.rotation.slerp(u, b.rotation).toRotationMatrix();
  const Eigen::Vector3d translation = (1 - u) * a.translation + u * b.translation;
  const Eigen::Vector3d pivot = animation.pivot;
  pose.world.setIdentity();
  pose.world.topLeftCorner<3, 3>() = rotation;
  pose.world.topRightCorner<3, 1>() = animation.scale * (pivot + translation - rotation * pivot);
  return pose;
}

// glTF's y up -> Blender's z up: (x, y, z) -> (x, -z, y).
Eigen::Matrix4d in_blender_axes(const Eigen::Matrix4d& m) {
  Eigen::Matrix4d c = Eigen::Matrix4d::Zero();
  c(0, 0) = 1;
  c(1, 2) = -1;
  c(2, 1) = 1;
  c(3, 3) = 1;
  return c * m * c.transpose();
}

nlohmann::json run_blender(const ScratchDir& dir, const std::filesystem::path& glb, int fps,
                           const std::string& frames) {
  const auto script = dir / "sample.py";
  const auto out = dir / ("samples_" + std::to_string(fps) + ".json");
  std::ofstream(script) << kScript;
  const auto result = run_command("blender -b --factory-startup --python-exit-code 1 --python " +
                                  shell_quoted(script.string()) + " -- " +
                                  shell_quoted(glb.string()) + " " + std::to_string(fps) + " " +
                                  shell_quoted(frames) + " " + shell_quoted(out.string()));
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  return nlohmann::json::parse(read_file(out));
}

// Compares Blender's samples with the animation at glTF frame = Blender frame * rate / fps.
void expect_samples(const GltfAnimation& animation, const nlohmann::json& blender, double fps) {
  double worst_weight = 0, worst_matrix = 0;
  for (const auto& sample : blender["samples"]) {
    const double frame = sample["frame"].get<double>() * kRate / fps;
    const Pose pose = pose_at(animation, frame);
    for (std::size_t t = 0; t < animation.targets.size(); ++t) {
      const double got = sample["keys"][animation.targets[t].name];
      worst_weight = std::max(worst_weight, std::abs(got - pose.weights[t]));
      EXPECT_NEAR(got, pose.weights[t], 1e-4) << animation.targets[t].name << " at " << frame;
    }
    const Eigen::Matrix4d expected = in_blender_axes(pose.world);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        const double got = sample["matrix"][r][c];
        worst_matrix = std::max(worst_matrix, std::abs(got - expected(r, c)));
        EXPECT_NEAR(got, expected(r, c), 1e-4) << "matrix " << r << "," << c << " at " << frame;
      }
    }
  }
  std::printf("Blender at %g fps: %zu frames, worst weight error %.2e, worst matrix error %.2e\n",
              fps, blender["samples"].size(), worst_weight, worst_matrix);
}

class GltfAnimationBlender : public ::testing::Test {
 protected:
  void SetUp() override {
    if (oracle_missing(missing_programs({"blender"}))) return;
    write_gltf_animation(glb_, animation_);
  }
  ScratchDir dir_{"gltf_animation_blender"};
  GltfAnimation animation_ = test_animation();
  std::filesystem::path glb_ = dir_ / "head.glb";
};

// At the file's rate Blender's frame f is the file's frame f: the keys themselves, midpoints
// between them (subframe 0.5), a quarter of the way, and past the end (the last key holds).
TEST_F(GltfAnimationBlender, AtTheFilesRateFramesAreKeys) {
  const auto blender = run_blender(dir_, glb_, 25, "[0, 1, 4, 11, 2.5, 6.5, 7.25, 14]");
  EXPECT_EQ(blender["fps"], 25);
  EXPECT_EQ(blender["parent"], "head");
  expect_samples(animation_, blender, 25.0);
}

// At Blender's default 24 fps the importer puts time t on frame 24 t.
TEST_F(GltfAnimationBlender, AtBlendersDefaultRateTimeIsFrameOver24) {
  const auto blender = run_blender(dir_, glb_, 0, "[0, 3, 5, 8, 10]");
  EXPECT_EQ(blender["fps"], 24);
  expect_samples(animation_, blender, 24.0);
}

}  // namespace
}  // namespace lasyn
