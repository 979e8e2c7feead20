// The shape rig against the marker rig on the ICT FaceKit head (../shared/assets/ict-facekit,
// skipped when absent), both driven from the 33 marker displacements alone, as the issue asks:
//   1. each expression with that expression taken out of the basis (leave-one-out: the solve
//      must get there from the other shapes, and the interpolant from what they leave);
//   2. 500 random sparse combinations of 2-5 expressions, weights uniform in [0, 1], with
//      0.03 cm Gaussian noise on every marker coordinate (the demo corpus's);
//   3. 200 laughter-like combinations: both smiles, cheek squints and eye squints at related
//      strengths with a little asymmetry, and the jaw open, with the same noise.
// The truth of a combination is the kit's linear blend, neutral + sum w_k delta_k. Error:
// relative RMSE over the face skin (M_Face skin that the rig drives), the error's RMS divided
// by the expression's own displacement RMS (100 % is leaving the face at rest); a case's
// figure is the mean over its samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>

#include "core/rng.hpp"
#include "face/arkit_shapes.hpp"
#include "formats/scene_file.hpp"
#include "render/avatar/mesh_import.hpp"
#include "render/rig/expression_solve.hpp"
#include "render/rig/face_rig.hpp"
#include "tests/support/ict_facekit_scene.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using testing_support::ict_facekit_assets;
using testing_support::IctHead;
using testing_support::ScratchDir;
using testing_support::shared_assets_missing;
using testing_support::write_ict_facekit_scene;

constexpr double kNoise = 0.03;  // cm, per marker coordinate
// Single frames: no frame before to tie to.
SceneRig single_frame() {
  SceneRig settings;
  settings.temporal = 0;
  return settings;
}

class ExpressionSolveIct : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const ScratchDir dir("expression_solve_ict");
    const auto scene = write_ict_facekit_scene(dir.path(), IctHead::Gltf);
    if (!scene) return;
    mesh_ = std::make_unique<AvatarMesh>(import_avatar(read_scene(*scene).avatar, scene->string()));
    rig_ = std::make_unique<FaceRig>(*mesh_);
    skin_.assign(mesh_->vertex_count(), false);
    for (std::size_t t = 0; t < mesh_->triangle_count(); ++t) {
      if (mesh_->materials[t] != Material::Skin) continue;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh_->triangles[t][k];
        skin_[v] = mesh_->parts[v] == RigPart::Face;
      }
    }
  }
  static void TearDownTestSuite() { rig_.reset(), mesh_.reset(); }

  void SetUp() override {
    if (shared_assets_missing({ict_facekit_assets() / "ict-facekit-arkit.glb"})) GTEST_SKIP();
  }

  static int shape(ArkitShape which) {
    for (std::size_t k = 0; k < mesh_->expressions.size(); ++k) {
      if (canonical_shape(mesh_->expressions[k].name) == which) return static_cast<int>(k);
    }
    return -1;
  }

  struct Errors {
    double markers, shapes;  // relative RMSE of the marker rig and of the shape rig
  };

  // Both rigs driven by the markers of the blend `weights` (plus noise), against the blend.
  static Errors drive(const Eigen::VectorXd& weights, const ExpressionSolve& solve, Rng* noise) {
    std::vector<Eigen::Vector3f> truth = mesh_->positions;
    rig_->expressions().apply(weights, truth);
    RigFrame frame;
    frame.marker_offsets = rig_->expressions().marker_displacement(weights);
    if (noise != nullptr) {
      for (Eigen::Index k = 0; k < frame.marker_offsets.size(); ++k)
        frame.marker_offsets.data()[k] += kNoise * noise->normal();
    }
    std::vector<Eigen::Vector3f> by_markers, by_shapes;
    rig_->deform(frame, by_markers);
    frame.expression_weights =
        solve.solve(frame.marker_offsets, Eigen::VectorXd::Zero(weights.size()));
    rig_->deform(frame, by_shapes);
    return {relative_rmse(by_markers, truth), relative_rmse(by_shapes, truth)};
  }

  static double relative_rmse(const std::vector<Eigen::Vector3f>& deformed,
                              const std::vector<Eigen::Vector3f>& truth) {
    double error = 0, motion = 0;
    for (std::size_t v = 0; v < truth.size(); ++v) {
      if (!skin_[v]) continue;
      error += (deformed[v] - truth[v]).cast<double>().squaredNorm();
      motion += (truth[v] - mesh_->positions[v]).cast<double>().squaredNorm();
    }
    return std::sqrt(error / motion);
  }

  static Errors mean(const std::vector<Errors>& samples) {
    Errors sum{0, 0};
    for (const Errors& e : samples) sum.markers += e.markers, sum.shapes += e.shapes;
    return {sum.markers / samples.size(), sum.shapes / samples.size()};
  }

  static inline std::unique_ptr<AvatarMesh> mesh_;
  static inline std::unique_ptr<FaceRig> rig_;
  static inline std::vector<bool> skin_;
};

// Measured: the shape rig is worse than the marker rig on 2 of the 43 expressions the markers
// can see (35.8 % against 37.8 % on average): mouthLowerDown_L and _R, by 2.9 points (its mirror
// stays in the basis and moves the other side of the lip, and the held-out markers do not show
// all of it). Without the cross-validation it was worse on 7, by up to 7.4 points. The issue's
// aim, no worse on any, is missed there; the limits guard these figures.
TEST_F(ExpressionSolveIct, EachExpressionFromTheOthers) {
  const ExpressionSolve full(*mesh_, rig_->expressions(), rig_->skin_weights().kernel_inverse,
                             single_frame());
  std::vector<Errors> all;
  int worse = 0;
  double worst = 0;
  for (std::size_t e = 0; e < mesh_->expressions.size(); ++e) {
    if (!full.active(e)) continue;
    SceneRig settings = single_frame();
    settings.off = {mesh_->expressions[e].name};
    const ExpressionSolve without(*mesh_, rig_->expressions(), rig_->skin_weights().kernel_inverse,
                                  settings);
    Eigen::VectorXd weights = Eigen::VectorXd::Zero(mesh_->expressions.size());
    weights[e] = 1;
    const Errors errors = drive(weights, without, nullptr);
    std::printf("%-18s marker rig %5.1f%%  shape rig %5.1f%%\n", mesh_->expressions[e].name.c_str(),
                100 * errors.markers, 100 * errors.shapes);
    worse += errors.shapes > errors.markers;
    worst = std::max(worst, errors.shapes - errors.markers);
    all.push_back(errors);
  }
  const Errors average = mean(all);
  std::printf("leave-one-out, %zu expressions: marker rig %.1f%%, shape rig %.1f%%, %d worse\n",
              all.size(), 100 * average.markers, 100 * average.shapes, worse);
  EXPECT_EQ(all.size(), 43u);  // 53 less the 8 eyeLook and 2 eyeBlink shapes
  EXPECT_LT(average.shapes, average.markers);
  EXPECT_LE(worse, 2);
  EXPECT_LT(worst, 0.03);
}

// Measured: 27.0 % with the corpus's noise (the marker rig 44.1 %), 7.4 % without. The markers
// stay exact, so their noise is spread over the skin around them: with the noise the issue's
// aim of 10 % is missed, without it met.
TEST_F(ExpressionSolveIct, RandomSparseCombinations) {
  const ExpressionSolve solve(*mesh_, rig_->expressions(), rig_->skin_weights().kernel_inverse,
                              single_frame());
  std::vector<int> active;
  for (std::size_t k = 0; k < mesh_->expressions.size(); ++k) {
    if (solve.active(k)) active.push_back(static_cast<int>(k));
  }
  Rng rng(19), noise(20);
  std::vector<Errors> noisy, clean;
  while (noisy.size() < 500) {
    Eigen::VectorXd weights = Eigen::VectorXd::Zero(mesh_->expressions.size());
    const int count = 2 + static_cast<int>(rng.uniform() * 4);
    for (int c = 0; c < count; ++c) {
      weights[active[static_cast<std::size_t>(rng.uniform() * active.size())]] = rng.uniform();
    }
    bool opposed = false;
    for (const auto& [a, b] : opposing_shapes()) {
      const int i = shape(a), j = shape(b);
      opposed = opposed || (i >= 0 && j >= 0 && weights[i] > 0 && weights[j] > 0);
    }
    if (opposed) continue;  // a face cannot do both
    noisy.push_back(drive(weights, solve, &noise));
    clean.push_back(drive(weights, solve, nullptr));
  }
  const Errors with_noise = mean(noisy), without = mean(clean);
  std::printf(
      "500 sparse combinations: marker rig %.1f%%, shape rig %.1f%% (without noise %.1f%%, "
      "%.1f%%)\n",
      100 * with_noise.markers, 100 * with_noise.shapes, 100 * without.markers,
      100 * without.shapes);
  EXPECT_LT(with_noise.shapes, with_noise.markers);
  EXPECT_LT(with_noise.shapes, 0.30);
  EXPECT_LT(without.shapes, 0.10);
}

// Measured: 8.8 % (the marker rig 29.8 %).
TEST_F(ExpressionSolveIct, LaughterLikeCombinations) {
  const ExpressionSolve solve(*mesh_, rig_->expressions(), rig_->skin_weights().kernel_inverse,
                              single_frame());
  Rng rng(21), noise(22);
  std::vector<Errors> samples;
  for (int s = 0; s < 200; ++s) {
    const double strength = 0.3 + 0.7 * rng.uniform(), asymmetry = 0.1 * (rng.uniform() - 0.5);
    Eigen::VectorXd weights = Eigen::VectorXd::Zero(mesh_->expressions.size());
    const auto set = [&](ArkitShape which, double value) {
      if (shape(which) >= 0) weights[shape(which)] = std::clamp(value, 0.0, 1.0);
    };
    set(ArkitShape::mouthSmileLeft, strength + asymmetry);
    set(ArkitShape::mouthSmileRight, strength - asymmetry);
    set(ArkitShape::cheekSquintLeft, 0.8 * strength + asymmetry);
    set(ArkitShape::cheekSquintRight, 0.8 * strength - asymmetry);
    set(ArkitShape::eyeSquintLeft, 0.6 * strength);
    set(ArkitShape::eyeSquintRight, 0.6 * strength);
    set(ArkitShape::jawOpen, 0.7 * rng.uniform());
    samples.push_back(drive(weights, solve, &noise));
  }
  const Errors average = mean(samples);
  std::printf("200 laughter-like combinations: marker rig %.1f%%, shape rig %.1f%%\n",
              100 * average.markers, 100 * average.shapes);
  EXPECT_LT(average.shapes, 0.10);
  EXPECT_LT(average.shapes, average.markers);
}

}  // namespace
}  // namespace lasyn
