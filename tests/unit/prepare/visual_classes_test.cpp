#include "prepare/visual_classes.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

GaussianMixture mixture(const std::array<double, 3>& variances) {
  GaussianMixture gmm;
  gmm.weights = Eigen::Vector3d::Constant(1.0 / 3);
  gmm.means = Eigen::MatrixXd::Zero(3, 2);
  for (const double v : variances) gmm.covariances.push_back(v * Eigen::Matrix2d::Identity());
  return gmm;
}

// Two markers (6 coordinates); frames 0-1 belong to component 0, 2-3 to 1, 4-5 to 2.
struct Frames {
  Eigen::MatrixXd markers = Eigen::MatrixXd::Zero(6, 6);
  Eigen::MatrixXd posteriors = Eigen::MatrixXd::Zero(6, 3);
  Frames() {
    for (int t = 0; t < 6; ++t) posteriors(t, t / 2) = 1;
    markers.row(0) << 0, 3, 0, 1, 0, 0;  // component 0: marker 0 moved by 2 on average
    markers.row(1) << 0, 1, 0, 1, 0, 0;
    markers.row(2) << 0, 0, 0, 1, 0, 0;  // component 1: the still one
    markers.row(3) << 0, 0, 0, 1, 0, 0;
    markers.row(4) << 0, 0, 0, 1, 0.5, 0;  // component 2: marker 1 moved by 0.5
    markers.row(5) << 0, 0, 0, 1, 0.5, 0;
  }
};

TEST(VisualClasses, TheStillestComponentIsNeutralAndTheOthersGoByDeformation) {
  const Frames f;
  const VisualClasses c = name_visual_classes(mixture({4.0, 0.1, 1.0}), f.posteriors, f.markers);
  EXPECT_EQ(c.component, (std::array<int, 3>{1, 2, 0}));
  EXPECT_EQ(c.neutral, f.markers.row(2).transpose());
  EXPECT_DOUBLE_EQ(c.spread[0], 0.2);
  EXPECT_DOUBLE_EQ(c.spread[2], 8.0);
  EXPECT_DOUBLE_EQ(c.magnitude[0], 0.0);
  // RMS over the two markers of their displacement: sqrt((0.5^2 + 0) / 2), sqrt((2^2 + 0) / 2).
  EXPECT_DOUBLE_EQ(c.magnitude[1], std::sqrt(0.125));
  EXPECT_DOUBLE_EQ(c.magnitude[2], std::sqrt(2.0));
  EXPECT_EQ(c.mean_faces.row(2), (f.markers.row(0) + f.markers.row(1)) / 2);
}

TEST(VisualClasses, PosteriorsAreReorderedIntoClassColumns) {
  const Frames f;
  const VisualClasses c = name_visual_classes(mixture({4.0, 0.1, 1.0}), f.posteriors, f.markers);
  const Eigen::MatrixXd by_class = c.class_posteriors(f.posteriors);
  EXPECT_EQ(by_class.col(0), f.posteriors.col(1));
  EXPECT_EQ(by_class.col(1), f.posteriors.col(2));
  EXPECT_EQ(by_class.col(2), f.posteriors.col(0));
}

TEST(VisualClasses, TheNeutralFaceIsThePosteriorWeightedMean) {
  Frames f;
  f.posteriors.row(4) << 0, 0.5, 0.5;  // half of frame 4 counts as neutral
  const VisualClasses c = name_visual_classes(mixture({4.0, 0.1, 1.0}), f.posteriors, f.markers);
  Eigen::VectorXd expected = (f.markers.row(2) + f.markers.row(3) + 0.5 * f.markers.row(4)) / 2.5;
  EXPECT_TRUE(c.neutral.isApprox(expected, 1e-15));
}

TEST(VisualClasses, NeedsThreeComponents) {
  GaussianMixture gmm = mixture({1, 2, 3});
  gmm.weights = Eigen::Vector2d(0.5, 0.5);
  EXPECT_THROW(name_visual_classes(gmm, Eigen::MatrixXd::Zero(6, 2), Frames().markers), Error);
}

}  // namespace
}  // namespace lasyn
