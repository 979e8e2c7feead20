// The marker-to-expression solve on a head of 33 vertices, one per marker, with random shapes
// under ARKit names: what it recovers, what it holds at 0, the opposing pairs, the trust in
// shapes that cannot explain the markers, and the temporal term's calming of noise.
#include "render/rig/expression_solve.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

const char* const kNames[] = {"jawOpen",      "mouthLeft",    "mouthRight", "eyeLookUp_L",
                              "mouthSmile_L", "mouthSmile_R", "wrinkle"};
constexpr int kShapes = 7;
// The marker interpolant's kernel for markers too far apart to reach each other: it predicts a
// marker left out of it at rest.
const Eigen::MatrixXd kApart = Eigen::MatrixXd::Identity(kMarkerCount, kMarkerCount);

AvatarMesh shaped_head(std::uint64_t seed) {
  AvatarMesh mesh;
  Rng rng(seed);
  for (int m = 0; m < kMarkerCount; ++m) {
    mesh.positions.emplace_back(static_cast<float>(m), 0, 0);
    mesh.marker_vertices[m] = m;
  }
  for (const char* name : kNames) {
    ExpressionShape shape{name, {}, {}};
    for (int m = 0; m < kMarkerCount; ++m) {
      shape.vertices.push_back(m);
      shape.deltas.emplace_back(rng.normal(0, 0.3), rng.normal(0, 0.3), rng.normal(0, 0.3));
    }
    mesh.expressions.push_back(shape);
  }
  return mesh;
}

SceneRig exact() {
  SceneRig settings;
  settings.ridge = 1e-9, settings.l1 = 0, settings.temporal = 0, settings.marker_noise = 0;
  return settings;
}

Eigen::Matrix3Xd markers_of(const ExpressionBlend& blend, const Eigen::VectorXd& weights) {
  return blend.marker_displacement(weights);
}

TEST(ExpressionSolve, RecoversWeightsTheMarkersDetermine) {
  const AvatarMesh mesh = shaped_head(1);
  const ExpressionBlend blend(mesh);
  const ExpressionSolve solve(mesh, blend, kApart, exact());
  Eigen::VectorXd truth(kShapes);
  truth << 0.7, 0.0, 0.4, 0.0, 0.9, 0.2, 0.5;
  const Eigen::VectorXd w = solve.solve(markers_of(blend, truth), Eigen::VectorXd::Zero(kShapes));
  EXPECT_LT((w - truth).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_FALSE(solve.active(3));  // eyeLookUp: the markers do not see the eyes turn
}

TEST(ExpressionSolve, HoldsShapesOffAndNeverBothOfAnOpposingPair) {
  const AvatarMesh mesh = shaped_head(2);
  const ExpressionBlend blend(mesh);
  SceneRig settings = exact();
  settings.off = {"wrinkle"};
  const ExpressionSolve solve(mesh, blend, kApart, settings);
  Eigen::VectorXd impossible(kShapes);  // the mouth pulled both ways at once
  impossible << 0.3, 0.6, 0.15, 0.0, 0.5, 0.5, 0.0;
  const Eigen::VectorXd w =
      solve.solve(markers_of(blend, impossible), Eigen::VectorXd::Zero(kShapes));
  EXPECT_EQ(w[3], 0.0);
  EXPECT_EQ(w[6], 0.0);
  EXPECT_EQ(w[2], 0.0) << w.transpose();  // the weaker of the two
  EXPECT_GT(w[1], 0.3);
  settings.off = {"frown"};
  EXPECT_THROW(ExpressionSolve(mesh, blend, kApart, settings), Error);
  settings.off.clear();
  settings.ridge = -1;
  EXPECT_THROW(ExpressionSolve(mesh, blend, kApart, settings), Error);
}

// Markers that move in no way the shapes can: the shapes are distrusted and the weights drop
// to 0, leaving the marker interpolant to do it all; a tenth of the motion unexplained is
// still trusted whole.
TEST(ExpressionSolve, TrustsShapesOnlyAsFarAsTheyExplainTheMarkers) {
  const AvatarMesh mesh = shaped_head(3);
  const ExpressionBlend blend(mesh);
  SceneRig settings = exact();
  const ExpressionSolve solve(mesh, blend, kApart, settings);
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(kShapes);
  truth[0] = 0.8;
  const Eigen::Matrix3Xd shaped = markers_of(blend, truth);
  Rng rng(4);
  Eigen::Matrix3Xd other(3, kMarkerCount);
  for (Eigen::Index k = 0; k < other.size(); ++k) other.data()[k] = rng.normal(0, 0.3);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(kShapes);
  EXPECT_EQ(solve.solve(other * 5, zero).norm(), 0.0);
  // A small unexplained part keeps the weights whole.
  const Eigen::VectorXd w = solve.solve(shaped + 0.05 * other, zero);
  EXPECT_NEAR(w[0], 0.8, 0.1);
}

TEST(ExpressionSolve, TheTemporalTermCalmsNoisyFrames) {
  const AvatarMesh mesh = shaped_head(5);
  const ExpressionBlend blend(mesh);
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(kShapes);
  truth[0] = 0.5, truth[4] = 0.6;
  Rng rng(6);
  std::vector<Eigen::Matrix3Xd> frames;
  for (int f = 0; f < 200; ++f) {
    Eigen::Matrix3Xd noisy = markers_of(blend, truth);
    for (Eigen::Index k = 0; k < noisy.size(); ++k) noisy.data()[k] += rng.normal(0, 0.05);
    frames.push_back(noisy);
  }
  const auto jitter = [&](double temporal) {
    SceneRig settings;
    settings.temporal = temporal;
    const std::vector<Eigen::VectorXd> w =
        ExpressionSolve(mesh, blend, kApart, settings).solve_sequence(frames);
    double sum = 0;
    for (std::size_t f = 101; f < w.size(); ++f) sum += (w[f] - w[f - 1]).squaredNorm();
    return std::sqrt(sum / 99);
  };
  const double free = jitter(0), tied = jitter(1.0);
  std::printf("frame-to-frame weight change: %.4f untied, %.4f tied\n", free, tied);
  EXPECT_LT(tied, 0.5 * free);
}

}  // namespace
}  // namespace lasyn
