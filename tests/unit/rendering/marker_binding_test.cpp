#include "rendering/marker_binding.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/rng.hpp"
#include "face/marker_set.hpp"
#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;

// The avatar: the template scaled, turned and moved, so that the retargeting is a similarity.
struct Similar {
  double scale = 0.9;
  Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Vector3d translation{0.5, -1.0, 2.0};
  Eigen::Matrix3Xd apply(const Eigen::Matrix3Xd& p) const {
    return ((scale * rotation) * p).colwise() + translation;
  }
};

Eigen::Matrix3Xd jitter(const Eigen::Matrix3Xd& points, double sd, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::Matrix3Xd out = points;
  for (Eigen::Index i = 0; i < out.size(); ++i) out.data()[i] += rng.normal(0, sd);
  return out;
}

// With the template's own markers the binding is the retargeting, to the last bit.
TEST(MarkerBinding, IsTheRetargetingForTheTemplatesMarkers) {
  const Eigen::Matrix3Xd actor = template_layout().rest;
  const Eigen::Matrix3Xd avatar = jitter(1.1 * actor, 0.3, 1);
  const MarkerBinding binding(template_layout(), actor, avatar);
  const Eigen::Matrix3Xd frame = jitter(actor, 0.4, 2);
  EXPECT_EQ(binding.offsets(frame), Retargeting(actor, avatar).offsets(frame));
}

// A corpus without three of the template's markers and with three of its own: the missing
// markers move as the bound markers around them say. Under an affine displacement field, which
// the interpolant reproduces exactly, that is the field itself at the missing markers' places.
TEST(MarkerBinding, FillsMissingTemplateMarkersFromTheBoundOnes) {
  const std::vector<std::string> dropped{"BROW_L_MID", "CHEEK_R", "JAW_L"};
  std::vector<std::string> names;
  for (const std::string& name : template_layout().names)
    if (std::find(dropped.begin(), dropped.end(), name) == dropped.end()) names.push_back(name);
  Eigen::Matrix3Xd extra(3, 3);
  extra << 2.0, -2.0, 0.0, -3.0, -3.0, 6.0, 10.0, 10.0, 10.0;
  for (const char* name : {"Face:A", "Face:B", "Face:C"}) names.emplace_back(name);
  Eigen::Matrix3Xd neutral(3, static_cast<Eigen::Index>(names.size()));
  for (std::size_t i = 0; i + 3 < names.size(); ++i)
    neutral.col(static_cast<Eigen::Index>(i)) = template_layout().rest.col(*marker_index(names[i]));
  neutral.rightCols(3) = extra;
  const MarkerLayout layout = marker_layout(names, neutral);

  const Similar s;
  const MarkerBinding binding(layout, neutral, s.apply(template_layout().rest));
  EXPECT_LT((binding.bound_positions().rightCols(3) - s.apply(extra)).cwiseAbs().maxCoeff(), 1e-9);

  Eigen::Matrix3d a;
  a << 0.02, -0.05, 0.01, 0.04, 0.03, -0.02, 0.0, 0.01, 0.05;
  const Eigen::Vector3d b(0.1, 0.3, -0.2);
  const Eigen::Matrix3Xd frame = neutral + ((a * neutral).colwise() + b);
  const Eigen::Matrix3Xd offsets = binding.offsets(frame);
  ASSERT_EQ(offsets.cols(), kMarkerCount);
  const Eigen::Matrix3Xd truth =
      (s.scale * s.rotation) * ((a * template_layout().rest).colwise() + b);
  for (int t = 0; t < kMarkerCount; ++t)
    EXPECT_LT((offsets.col(t) - truth.col(t)).norm(), 1e-9) << marker_set()[t].name;
  EXPECT_EQ(error_of([&] { binding.offsets(frame.leftCols(5)); }),
            "marker binding: expected 3 x 33 finite marker positions, got 3 x 5");
}

TEST(MarkerBinding, NeedsFourTemplateMarkers) {
  Eigen::Matrix3Xd neutral = template_layout().rest.leftCols(5);
  const MarkerLayout layout =
      marker_layout({"CHIN_C", "CHIN_L", "CHIN_R", "Face:A", "Face:B"}, neutral);
  EXPECT_EQ(error_of([&] { MarkerBinding(layout, neutral, template_layout().rest); }),
            "the motion has 3 of the template's 33 markers; binding it to the avatar needs at "
            "least 4");
}

}  // namespace
}  // namespace lasyn
