#include "corpus/import/head_frame_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "face/marker_set.hpp"

namespace lasyn {
namespace {

constexpr int kFrames = 40;

HeadPose pose_at(int f) {
  HeadPose pose;
  pose.translation = Eigen::Vector3d(30 + 0.5 * f, 150 + std::sin(f), -20);
  pose.rotation_deg = Eigen::Vector3d(10 * std::sin(0.3 * f), 25 * std::cos(0.2 * f), 5);
  return pose;
}

// Template markers `present` at the template with the face (not the skull) moving, and `extra`
// head-frame points (the first `rigid_extras` of them on a head rig, the others kept), all seen
// in the world through pose_at.
struct Recording {
  WorldMarkers world;
  Eigen::MatrixXd truth;  // frames x 3 markers: the head-frame template markers, then the extra

  Recording(const std::vector<int>& present, const Eigen::Matrix3Xd& extra, int rigid_extras) {
    world.template_indices = present;
    const Eigen::Matrix3Xd rest = template_positions(present);
    const auto p = rest.cols(), e = extra.cols();
    truth.resize(kFrames, 3 * (p + e));
    Eigen::MatrixXd world_points(kFrames, 3 * (p + e));
    for (int f = 0; f < kFrames; ++f) {
      Eigen::Matrix3Xd head(3, p + e);
      head << rest, extra;
      for (Eigen::Index m = 0; m < p; ++m)
        if (!marker_set()[present[static_cast<std::size_t>(m)]].stable)
          head.col(m) += 0.4 * std::sin(0.5 * f + m) * Eigen::Vector3d(0.3, 1, 0.2);
      truth.row(f) = Eigen::Map<const Eigen::RowVectorXd>(head.data(), head.size());
      const Eigen::Matrix3Xd w = (pose_at(f).rotation() * head).colwise() + pose_at(f).translation;
      world_points.row(f) = Eigen::Map<const Eigen::RowVectorXd>(w.data(), w.size());
    }
    world.template_markers = world_points.leftCols(3 * p);
    world.rigid = world_points.middleCols(3 * p, 3 * rigid_extras);
    world.kept = world_points.rightCols(3 * (e - rigid_extras));
    for (Eigen::Index k = rigid_extras; k < e; ++k)
      world.kept_names.push_back("Face:Extra" + std::to_string(k));
  }
};

std::vector<int> template_without(const std::vector<std::string>& names) {
  std::vector<int> kept;
  for (int m = 0; m < kMarkerCount; ++m)
    if (std::find(names.begin(), names.end(), marker_set()[m].name) == names.end())
      kept.push_back(m);
  return kept;
}

// Part of the template (three stable markers left) and two markers of the corpus's own: the
// pose comes from the stable ones, and the kept markers follow the template's in the layout,
// resting where they sit in the head frame.
TEST(HeadFrameFit, CarriesPartOfTheTemplateAndTheCorpussOwnMarkers) {
  const std::vector<int> present = template_without({"FOREHEAD_R", "BROW_L_MID", "JAW_L"});
  Eigen::Matrix3Xd extra(3, 2);
  extra << 2, -2, -3, -3, 10, 10;
  const Recording r(present, extra, 0);
  const FaceMotion motion = fit_head_frame(r.world, 100, "take.c3d");
  ASSERT_EQ(motion.layout.size(), 32);
  EXPECT_EQ(motion.layout.names[0], "FOREHEAD_L");
  EXPECT_EQ(motion.layout.names[2], "BROW_L_IN");
  EXPECT_EQ(motion.layout.names[30], "Face:Extra0");
  EXPECT_LT((motion.markers - r.truth).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((motion.layout.rest.rightCols(2) - extra).cwiseAbs().maxCoeff(), 1e-9);
  for (int f = 0; f < kFrames; ++f) {
    EXPECT_LT((motion.head[f].translation - pose_at(f).translation).norm(), 1e-9) << f;
  }
}

// With the nose bridge the only skull marker of the template, the face steadies the first fit,
// and the head rig's rigid markers the second: a marker rigid with the skull then stays put in
// the head frame to within a micrometre, although the face around it moves by millimetres.
TEST(HeadFrameFit, RigidMarkersSteadyAHeadWithFewSkullMarkers) {
  const std::vector<int> present = template_without({"FOREHEAD_L", "FOREHEAD_C", "FOREHEAD_R"});
  Eigen::Matrix3Xd extra(3, 4);
  extra << 0, 5, -5, 3, 14, 11, 11, 8, 4, 2, 2, 8;  // three on a head rig, one on the temple
  const Recording r(present, extra, 3);
  const FaceMotion motion = fit_head_frame(r.world, 100, "take.c3d");
  ASSERT_EQ(motion.layout.size(), 31);
  const Eigen::MatrixXd temple = motion.markers.rightCols(3);
  const Eigen::RowVectorXd spread = temple.colwise().maxCoeff() - temple.colwise().minCoeff();
  EXPECT_LT(spread.maxCoeff(), 1e-4);
}

}  // namespace
}  // namespace lasyn
