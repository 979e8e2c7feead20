#include "face/head_pose_features.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "face/face_bvh.hpp"

namespace lasyn {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

Eigen::Matrix3d random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d random_axis(Rng& rng) {
  return Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
}

Eigen::Matrix3d random_matrix(Rng& rng) {
  Eigen::Matrix3d m;
  for (int k = 0; k < 9; ++k) m(k / 3, k % 3) = rng.normal();
  return m;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d k;
  k << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return k;
}

// Rodrigues' formula: the exponential map written out, not through Eigen's AngleAxis.
Eigen::Matrix3d rodrigues(const Eigen::Vector3d& degrees) {
  const double angle = degrees.norm() / kDegrees;
  const Eigen::Matrix3d k = skew(degrees.normalized());
  return Eigen::Matrix3d::Identity() + std::sin(angle) * k + (1 - std::cos(angle)) * k * k;
}

// The logarithm by the trace and the skew part, valid away from 0 and 180 degrees.
Eigen::Vector3d trace_logarithm_degrees(const Eigen::Matrix3d& r) {
  const double angle = std::acos((r.trace() - 1) / 2);
  const Eigen::Vector3d axis(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return axis / (2 * std::sin(angle)) * angle * kDegrees;
}

// Euler angles agree when they differ by whole turns.
double angle_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  double worst = 0;
  for (int k = 0; k < 3; ++k) {
    worst = std::max(worst, std::abs(std::remainder(a[k] - b[k], 360.0)));
  }
  return worst;
}

HeadPose random_pose(Rng& rng) {
  HeadPose pose;
  pose.translation = Eigen::Vector3d(rng.normal(0, 5), rng.normal(160, 5), rng.normal(0, 5));
  pose.rotation_deg =
      Eigen::Vector3d(rng.uniform(-85, 85), rng.uniform(-180, 180), rng.uniform(-180, 180));
  return pose;
}

TEST(HeadPoseFeatures, ReferenceItselfHasZeroRotationFeatures) {
  Rng rng(1);
  for (int trial = 0; trial < 100; ++trial) {
    HeadPose pose = random_pose(rng);
    const HeadPoseVector features = head_pose_features(pose, pose.rotation());
    EXPECT_EQ(features.head<3>(), pose.translation);
    EXPECT_LT(features.tail<3>().norm(), 1e-12);
  }
}

// The rotation vector of a known relative rotation, by two other computations: Rodrigues'
// formula for the exponential, the trace and skew part for the logarithm.
TEST(HeadPoseFeatures, RotationVectorAgreesWithRodriguesAndTheTrace) {
  Rng rng(2);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Matrix3d reference = random_rotation(rng);
    const Eigen::Vector3d v = rng.uniform(1, 170) * random_axis(rng);
    HeadPoseVector features;
    features << 1, 2, 3, v;
    const HeadPose pose = head_pose_from_features(features, reference);
    EXPECT_EQ(pose.translation, Eigen::Vector3d(1, 2, 3));
    EXPECT_LT((pose.rotation() - reference * rodrigues(v)).norm(), 1e-12);

    HeadPose direct;
    direct.rotation_deg = zxy_euler_degrees(reference * rodrigues(v));
    const Eigen::Vector3d computed = head_pose_features(direct, reference).tail<3>();
    EXPECT_LT((computed - v).norm(), 1e-9) << "angle " << v.norm();
    EXPECT_LT(
        (computed - trace_logarithm_degrees(reference.transpose() * direct.rotation())).norm(),
        1e-9);
  }
}

// Features and poses convert into each other exactly, for poses anywhere about references
// anywhere, and for rotations up to 170 degrees from the reference.
TEST(HeadPoseFeatures, RoundTripsRandomPoses) {
  Rng rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Matrix3d reference = random_rotation(rng);
    const HeadPose pose = random_pose(rng);
    const HeadPose back = head_pose_from_features(head_pose_features(pose, reference), reference);
    EXPECT_EQ(back.translation, pose.translation);
    EXPECT_LT(angle_distance(back.rotation_deg, pose.rotation_deg), 1e-9)
        << pose.rotation_deg.transpose() << " came back as " << back.rotation_deg.transpose();
  }
}

TEST(HeadPoseFeatures, RoundTripsUpTo170DegreesFromTheReference) {
  Rng rng(4);
  int tested = 0;
  while (tested < 500) {
    const Eigen::Matrix3d reference = random_rotation(rng);
    HeadPoseVector features;
    features << rng.normal(), rng.normal(), rng.normal(), rng.uniform(0, 170) * random_axis(rng);
    const HeadPose pose = head_pose_from_features(features, reference);
    // Euler angles themselves are ill-conditioned at gimbal lock (pitch +-90).
    if (std::abs(pose.rotation_deg.x()) > 85) continue;
    ++tested;
    const HeadPoseVector again = head_pose_features(pose, reference);
    EXPECT_LT((again - features).norm(), 1e-9) << "angle " << features.tail<3>().norm();
    const HeadPose back = head_pose_from_features(again, reference);
    EXPECT_LT(angle_distance(back.rotation_deg, pose.rotation_deg), 1e-9);
  }
}

TEST(HeadPoseFeatures, NearestRotationOfARotationIsItself) {
  Rng rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Matrix3d r = random_rotation(rng);
    EXPECT_LT((nearest_rotation(r) - r).norm(), 1e-14);
    EXPECT_LT((nearest_rotation(37.5 * r) - r).norm(), 1e-14);
    // The polar decomposition: any symmetric positive definite stretch is removed.
    const Eigen::Matrix3d a = random_matrix(rng);
    const Eigen::Matrix3d stretch = a * a.transpose() + 0.1 * Eigen::Matrix3d::Identity();
    EXPECT_LT((nearest_rotation(r * stretch) - r).norm(), 1e-10);
  }
  EXPECT_EQ(nearest_rotation(Eigen::Matrix3d::Zero()), Eigen::Matrix3d::Identity());
}

// For any matrix (reflections included), nothing near the answer is closer in Frobenius norm.
TEST(HeadPoseFeatures, NearestRotationBeatsNearbyRotations) {
  Rng rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d m = random_matrix(rng);
    const Eigen::Matrix3d r = nearest_rotation(m);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    const double best = (m - r).norm();
    for (int k = 0; k < 200; ++k) {
      const double size = std::pow(10.0, rng.uniform(-4, 0.5));
      EXPECT_GT((m - r * rodrigues(size * kDegrees * random_axis(rng))).norm(), best);
    }
  }
}

TEST(HeadPoseFeatures, NearestRotationRejectsNonFiniteMatrices) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { nearest_rotation(m); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("non-finite")));
}

// Perturbations in opposite pairs about a rotation average back to it exactly: their sum is the
// rotation times a symmetric positive definite matrix.
TEST(HeadPoseFeatures, MeanOfSymmetricPerturbationsIsTheCentre) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d centre = random_rotation(rng);
    std::vector<HeadPose> poses;
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector3d v = rng.uniform(1, 60) * random_axis(rng);
      for (const double sign : {1.0, -1.0}) {
        HeadPose pose;
        pose.rotation_deg = zxy_euler_degrees(centre * rodrigues(sign * v));
        poses.push_back(pose);
      }
    }
    EXPECT_LT((mean_rotation(poses) - centre).norm(), 1e-12);
  }
  EXPECT_EQ(mean_rotation({}), Eigen::Matrix3d::Identity());
}

// The chordal mean minimizes the summed squared Frobenius distance to the poses' rotations.
TEST(HeadPoseFeatures, MeanRotationMinimizesChordalDistance) {
  Rng rng(8);
  const Eigen::Matrix3d centre = random_rotation(rng);
  std::vector<HeadPose> poses;
  for (int k = 0; k < 30; ++k) {
    HeadPose pose;
    pose.rotation_deg =
        zxy_euler_degrees(centre * rodrigues(rng.uniform(0, 50) * random_axis(rng)));
    poses.push_back(pose);
  }
  const auto cost = [&](const Eigen::Matrix3d& r) {
    double sum = 0;
    for (const HeadPose& pose : poses) sum += (pose.rotation() - r).squaredNorm();
    return sum;
  };
  const Eigen::Matrix3d mean = mean_rotation(poses);
  const double best = cost(mean);
  for (int k = 0; k < 500; ++k) {
    const double size = std::pow(10.0, rng.uniform(-4, 0.5));
    EXPECT_GT(cost(mean * rodrigues(size * kDegrees * random_axis(rng))), best);
  }
}

}  // namespace
}  // namespace lasyn
