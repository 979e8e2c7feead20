#include "rendering/marker_binding.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "face/marker_set.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/jittered_points.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;
using testing_support::jitter;

// The avatar: the template scaled, turned and moved, so that the retargeting is a similarity.
struct Similar {
  double scale = 0.9;
  Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Vector3d translation{0.5, -1.0, 2.0};
  Eigen::Matrix3Xd apply(const Eigen::Matrix3Xd& p) const {
    return ((scale * rotation) * p).colwise() + translation;
  }
};

// With the template's own markers the binding is the retargeting, to the last bit.
TEST(MarkerBinding, IsTheRetargetingForTheTemplatesMarkers) {
  const Eigen::Matrix3Xd actor = template_layout().rest;
  const Eigen::Matrix3Xd avatar = jitter(1.1 * actor, 0.3, 1);
  const MarkerBinding binding(template_layout(), actor, avatar);
  const Eigen::Matrix3Xd frame = jitter(actor, 0.4, 2);
  EXPECT_EQ(binding.offsets(frame), Retargeting(actor, avatar).offsets(frame));
}

// A corpus without three of the template's markers and with three of its own, bound to an
// avatar that is the template scaled, turned and moved.
struct PartialCorpus {
  std::vector<std::string> names;
  Eigen::Matrix3Xd neutral;
  Similar s;

  PartialCorpus() {
    for (const std::string& name : template_layout().names)
      if (name != "BROW_L_MID" && name != "CHEEK_R" && name != "JAW_L") names.push_back(name);
    for (const char* name : {"Face:A", "Face:B", "Face:C"}) names.emplace_back(name);
    neutral.resize(3, static_cast<Eigen::Index>(names.size()));
    for (std::size_t i = 0; i + 3 < names.size(); ++i)
      neutral.col(static_cast<Eigen::Index>(i)) =
          template_layout().rest.col(*marker_index(names[i]));
    neutral.rightCols(3) << 2.0, -2.0, 0.0, -3.0, -3.0, 6.0, 10.0, 10.0, 10.0;
  }
  MarkerBinding binding() const {
    return MarkerBinding(marker_layout(names, neutral), neutral, s.apply(template_layout().rest));
  }
};

// The corpus's own markers are bound where the similarity takes them, and when the whole face
// moves as one, the missing markers move with it, retargeted as the others are.
TEST(MarkerBinding, FillsMissingTemplateMarkersFromTheBoundOnes) {
  const PartialCorpus c;
  const MarkerBinding binding = c.binding();
  EXPECT_LT((binding.bound_positions().rightCols(3) - c.s.apply(c.neutral.rightCols(3)))
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  const Eigen::Vector3d shift(0.1, 0.3, -0.2);
  const Eigen::Matrix3Xd offsets = binding.offsets(c.neutral.colwise() + shift);
  ASSERT_EQ(offsets.cols(), kMarkerCount);
  for (int t = 0; t < kMarkerCount; ++t)
    EXPECT_LT((offsets.col(t) - c.s.scale * c.s.rotation * shift).norm(), 1e-9)
        << marker_set()[t].name;
  EXPECT_EQ(error_of([&] { binding.offsets(c.neutral.leftCols(5)); }),
            "marker binding: expected 3 x 33 finite marker positions, got 3 x 5");
}

// A missing marker follows its neighbours, not the far side of the face: the missing mid-brow
// moves as the inner and outer brow do, and not at all when only the chin does.
TEST(MarkerBinding, AMissingMarkerFollowsItsNeighbours) {
  const PartialCorpus c;
  const MarkerBinding binding = c.binding();
  const auto moved = [&](const std::vector<std::string>& which, const Eigen::Vector3d& by) {
    Eigen::Matrix3Xd frame = c.neutral;
    for (const std::string& name : which)
      frame.col(std::find(c.names.begin(), c.names.end(), name) - c.names.begin()) += by;
    return binding.offsets(frame);
  };
  const int brow = *marker_index("BROW_L_MID");
  const Eigen::Vector3d up(0, 0.5, 0);
  const Eigen::Vector3d raised = moved({"BROW_L_IN", "BROW_L_OUT"}, up).col(brow);
  EXPECT_GT(raised.dot(c.s.rotation * up) / (c.s.scale * up.squaredNorm()), 0.8);
  EXPECT_LT(moved({"CHIN_L", "CHIN_C", "CHIN_R"}, Eigen::Vector3d(0, -1.5, 0)).col(brow).norm(),
            1e-9);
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
