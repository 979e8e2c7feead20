#include "synthesis/visual_motion_synthesis.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::ScratchDir;

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr int kComponents = 3;

Eigen::MatrixXd normal_matrix(Rng& rng, Eigen::Index rows, Eigen::Index cols, double sd) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) m(r, c) = rng.normal(0, sd);
  }
  return m;
}

// A small model: an orthonormal basis from the QR factorisation of a seeded random matrix and
// a head reference turned by 10 degrees, so that the reference enters every conversion.
VisualModel small_model() {
  Rng rng(7);
  VisualModel model;
  model.frame_rate = 100;
  model.markers = template_layout().names;
  model.neutral = neutral_template();
  model.pca_mean = normal_matrix(rng, 99, 1, 0.05);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(normal_matrix(rng, 99, kComponents, 1));
  model.pca_basis = qr.householderQ() * Eigen::MatrixXd::Identity(99, kComponents);
  model.pca_eigenvalues = Eigen::VectorXd::LinSpaced(99, 1, 0.01);
  model.head_reference =
      Eigen::AngleAxisd(10 / kDegrees, Eigen::Vector3d(1, 2, 2).normalized()).toRotationMatrix();
  return model;
}

// Scores of about a centimetre, head translations of a few and rotations of up to 20 degrees.
Eigen::MatrixXd random_statics(Rng& rng, Eigen::Index frames) {
  Eigen::MatrixXd statics(frames, kComponents + 6);
  statics.leftCols(kComponents) = normal_matrix(rng, frames, kComponents, 1);
  statics.middleCols(kComponents, 3) = normal_matrix(rng, frames, 3, 3);
  statics.rightCols(3) = normal_matrix(rng, frames, 3, 8);
  return statics;
}

// The exponential map by Rodrigues' formula, independent of Eigen's AngleAxis.
Eigen::Matrix3d rodrigues(const Eigen::Vector3d& degrees) {
  const double angle = degrees.norm() / kDegrees;
  const Eigen::Vector3d a = degrees.normalized();
  Eigen::Matrix3d k;
  k << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return Eigen::Matrix3d::Identity() + std::sin(angle) * k + (1 - std::cos(angle)) * k * k;
}

TEST(VisualMotionSynthesis, TheBasisIsOrthonormal) {
  const VisualModel model = small_model();
  EXPECT_LT((model.pca_basis.transpose() * model.pca_basis -
             Eigen::MatrixXd::Identity(kComponents, kComponents))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

TEST(VisualMotionSynthesis, MarkersAreNeutralPlusMeanPlusBasisTimesScores) {
  const VisualModel model = small_model();
  Rng rng(11);
  const Eigen::MatrixXd statics = random_statics(rng, 5);
  const FaceMotion motion = motion_from_visual_features(model, statics);
  ASSERT_EQ(motion.frames(), 5u);
  ASSERT_EQ(motion.markers.cols(), 99);
  EXPECT_EQ(motion.frame_rate, 100);
  for (int t = 0; t < 5; ++t) {
    for (int d = 0; d < 99; ++d) {
      double expected = model.neutral[d] + model.pca_mean[d];
      for (int j = 0; j < kComponents; ++j) expected += model.pca_basis(d, j) * statics(t, j);
      EXPECT_NEAR(motion.markers(t, d), expected, 1e-12) << "frame " << t << " dim " << d;
    }
  }
}

TEST(VisualMotionSynthesis, HeadPoseIsTheReferenceTurnedByTheRotationVector) {
  const VisualModel model = small_model();
  Eigen::MatrixXd statics = Eigen::MatrixXd::Zero(2, kComponents + 6);
  statics.row(0).tail(6) << 1.5, -2, 0.25, 12, -5, 3;
  statics.row(1).tail(6) << 0, 0, 0, 0, 0, 0;  // the reference itself
  const FaceMotion motion = motion_from_visual_features(model, statics);
  EXPECT_TRUE(motion.head[0].translation.isApprox(Eigen::Vector3d(1.5, -2, 0.25), 1e-15));
  const Eigen::Matrix3d expected = model.head_reference * rodrigues(Eigen::Vector3d(12, -5, 3));
  EXPECT_LT((motion.head[0].rotation() - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((motion.head[1].rotation() - model.head_reference).cwiseAbs().maxCoeff(), 1e-12);
  // With no scores the face is the mean face.
  EXPECT_LT((motion.markers.row(1).transpose() - model.neutral - model.pca_mean).norm(), 1e-12);
}

TEST(VisualMotionSynthesis, FeaturesToMotionToFeaturesRoundTrips) {
  const VisualModel model = small_model();
  Rng rng(3);
  const Eigen::MatrixXd statics = random_statics(rng, 200);
  const Eigen::MatrixXd back =
      visual_features_from_motion(model, motion_from_visual_features(model, statics));
  ASSERT_EQ(back.rows(), 200);
  ASSERT_EQ(back.cols(), kComponents + 6);
  EXPECT_LT((back - statics).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(VisualMotionSynthesis, MotionOutsideTheSubspaceProjectsOntoIt) {
  const VisualModel model = small_model();
  Rng rng(5);
  const Eigen::MatrixXd statics = random_statics(rng, 4);
  FaceMotion motion = motion_from_visual_features(model, statics);
  // A deformation orthogonal to the basis changes no score.
  Eigen::VectorXd off = normal_matrix(rng, 99, 1, 0.3);
  off -= model.pca_basis * (model.pca_basis.transpose() * off);
  motion.markers.row(2) += off.transpose();
  const Eigen::MatrixXd back = visual_features_from_motion(model, motion);
  EXPECT_LT((back - statics).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(VisualMotionSynthesis, ABvhWrittenAndReadBackHoldsTheSameMotion) {
  const VisualModel model = small_model();
  Rng rng(9);
  const FaceMotion motion = motion_from_visual_features(model, random_statics(rng, 30));
  const ScratchDir dir("visual_motion_synthesis");
  write_face_motion(dir / "motion.bvh", motion);
  const FaceMotion read = read_face_motion(dir / "motion.bvh");
  ASSERT_EQ(read.frames(), 30u);
  EXPECT_NEAR(read.frame_rate, 100, 1e-9);
  // The BVH writer uses the shortest decimal that reads back to the same double.
  EXPECT_EQ((read.markers - motion.markers).cwiseAbs().maxCoeff(), 0.0);
  for (std::size_t t = 0; t < 30; ++t) {
    EXPECT_EQ(read.head[t].translation, motion.head[t].translation);
    EXPECT_LT((read.head[t].rotation() - motion.head[t].rotation()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(VisualMotionSynthesis, BadFeaturesAreErrors) {
  const VisualModel model = small_model();
  EXPECT_THROW(motion_from_visual_features(model, Eigen::MatrixXd::Zero(3, kComponents + 5)),
               Error);
  EXPECT_THROW(motion_from_visual_features(model, Eigen::MatrixXd::Zero(0, kComponents + 6)),
               Error);
  Eigen::MatrixXd statics = Eigen::MatrixXd::Zero(3, kComponents + 6);
  statics(1, 4) = std::numeric_limits<double>::quiet_NaN();
  try {
    motion_from_visual_features(model, statics);
    FAIL() << "NaN accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "visual features: row 1, column 4: value is not finite");
  }
  statics(1, 4) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(motion_from_visual_features(model, statics), Error);
}

TEST(VisualMotionSynthesis, BadModelsAndMotionsAreErrors) {
  const Eigen::MatrixXd statics = Eigen::MatrixXd::Zero(2, kComponents + 6);
  VisualModel model = small_model();
  model.neutral.resize(98);
  EXPECT_THROW(motion_from_visual_features(model, statics), Error);
  model = small_model();
  model.pca_basis.conservativeResize(90, kComponents);
  EXPECT_THROW(motion_from_visual_features(model, statics), Error);
  model = small_model();
  model.head_reference(0, 0) = 3;
  EXPECT_THROW(motion_from_visual_features(model, statics), Error);

  model = small_model();
  FaceMotion motion = motion_from_visual_features(model, statics);
  motion.head.pop_back();
  EXPECT_THROW(visual_features_from_motion(model, motion), Error);
  motion = motion_from_visual_features(model, statics);
  motion.head[1].rotation_deg.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(visual_features_from_motion(model, motion), Error);
  motion = motion_from_visual_features(model, statics);
  motion.markers.conservativeResize(2, 96);
  EXPECT_THROW(visual_features_from_motion(model, motion), Error);
  // Markers of another set, even of the same count, are not the model's.
  motion = motion_from_visual_features(model, statics);
  motion.layout.names[3] = "Face:Other";
  EXPECT_THROW(visual_features_from_motion(model, motion), Error);
  model.markers.pop_back();
  EXPECT_THROW(motion_from_visual_features(model, statics), Error);
  EXPECT_THROW(visual_features_from_motion(model, FaceMotion{}), Error);
}

}  // namespace
}  // namespace lasyn
