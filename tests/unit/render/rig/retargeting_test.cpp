#include "render/rig/retargeting.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "face/marker_layout.hpp"
#include "face/marker_set.hpp"
#include "tests/support/jittered_points.hpp"

namespace lasyn {
namespace {

using testing_support::jitter;

TEST(Retargeting, IdentityWhenLayoutsAgree) {
  const Eigen::Matrix3Xd neutral = template_layout().rest;
  const Retargeting retargeting(neutral, neutral);
  const Eigen::Matrix3Xd frame = jitter(neutral, 0.3, 1);
  EXPECT_LT((retargeting.offsets(frame) - (frame - neutral)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Retargeting, RecoversASimilarity) {
  const Eigen::Matrix3Xd actor = template_layout().rest;
  const double scale = 0.85;
  const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()))
                                       .matrix();
  const Eigen::Vector3d translation(1.0, -2.0, 0.5);
  const Eigen::Matrix3Xd avatar = ((scale * rotation) * actor).colwise() + translation;
  const Retargeting retargeting(actor, avatar);
  const Eigen::Matrix3Xd frame = jitter(actor, 0.3, 2);
  const Eigen::Matrix3Xd expected = (scale * rotation) * (frame - actor);
  EXPECT_LT((retargeting.offsets(frame) - expected).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Retargeting, WarpMapsNeutralOntoNeutralAndStaysSmooth) {
  const Eigen::Matrix3Xd actor = template_layout().rest;
  const Eigen::Matrix3Xd avatar = jitter(1.1 * actor, 0.4, 3);  // another face shape
  const Retargeting retargeting(actor, avatar);
  EXPECT_LT(retargeting.offsets(actor).cwiseAbs().maxCoeff(), 1e-9);
  // A small actor displacement becomes a similar-sized avatar displacement (scale ~1.1).
  Eigen::Matrix3Xd frame = actor;
  frame(1, *marker_index("LOWER_LIP_C")) -= 0.5;
  const Eigen::Matrix3Xd offsets = retargeting.offsets(frame);
  const Eigen::Vector3d moved = offsets.col(*marker_index("LOWER_LIP_C"));
  EXPECT_NEAR(moved.y(), -0.55, 0.1);
  // The warp's gradient is not a pure scaling: a little of the motion turns sideways.
  EXPECT_LT(std::abs(moved.x()) + std::abs(moved.z()), 0.25);
  EXPECT_LT(offsets.col(*marker_index("FOREHEAD_C")).norm(), 1e-9);
}

TEST(Retargeting, RejectsBadLayouts) {
  const Eigen::Matrix3Xd neutral = template_layout().rest;
  EXPECT_THROW(Retargeting(neutral, neutral.leftCols(10)), Error);
  EXPECT_THROW(Retargeting(neutral.leftCols(3), neutral.leftCols(3)), Error);
  Eigen::Matrix3Xd flat = neutral;
  flat.row(2).setZero();
  EXPECT_THROW(Retargeting(flat, flat), Error);
  Eigen::Matrix3Xd bad = neutral;
  bad(0, 0) = std::nan("");
  EXPECT_THROW(Retargeting(neutral, bad), Error);
  const Retargeting retargeting(neutral, neutral);
  EXPECT_THROW(retargeting.offsets(neutral.leftCols(5)), Error);
}

}  // namespace
}  // namespace lasyn
