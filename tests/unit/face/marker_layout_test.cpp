#include "face/marker_layout.hpp"

#include <gtest/gtest.h>

#include "face/face_motion.hpp"
#include "face/marker_set.hpp"
#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;

TEST(MarkerLayout, TheTemplateIsTheDefault) {
  const MarkerLayout& t = template_layout();
  ASSERT_EQ(t.size(), kMarkerCount);
  EXPECT_TRUE(t.is_template());
  EXPECT_EQ(t.coordinates(), 99);
  EXPECT_EQ(t.find("CHIN_C"), marker_index("CHIN_C"));
  EXPECT_EQ(t.find("Face:Chin"), std::nullopt);
  EXPECT_EQ(t.rest.col(*marker_index("NOSE_BRIDGE")), Eigen::Vector3d(0, 3.6, 10.4));
  EXPECT_TRUE(FaceMotion().layout.is_template());
}

// Template names rest at the template's place whatever is given; other names where given.
TEST(MarkerLayout, TemplateNamesKeepTheTemplatesRestPosition) {
  Eigen::Matrix3Xd rest(3, 2);
  rest << 1, 2, 3, 4, 5, 6;
  const MarkerLayout l = marker_layout({"Face:Extra", "CHIN_C"}, rest);
  EXPECT_EQ(l.rest.col(0), Eigen::Vector3d(1, 3, 5));
  EXPECT_EQ(l.rest.col(1), Eigen::Vector3d(0, -10.4, 9.9));
  EXPECT_FALSE(l.is_template());
  EXPECT_EQ(l.find("CHIN_C"), 1);
}

TEST(MarkerLayout, MotionsArePutInAnotherMarkerOrderByName) {
  FaceMotion motion;
  Eigen::Matrix3Xd rest(3, 3);
  rest << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  motion.layout = marker_layout({"A", "B", "C"}, rest);
  motion.markers = Eigen::MatrixXd::Zero(2, 9);
  for (int m = 0; m < 3; ++m) motion.markers.middleCols<3>(3 * m).setConstant(m);
  motion.head.resize(2);
  const FaceMotion ordered = with_marker_order(motion, {"C", "A", "B"}, "u.bvh");
  EXPECT_EQ(ordered.layout.names, (std::vector<std::string>{"C", "A", "B"}));
  EXPECT_EQ(ordered.markers.middleCols<3>(0), motion.markers.middleCols<3>(6));
  EXPECT_EQ(ordered.layout.rest.col(1), rest.col(0));
  EXPECT_EQ(error_of([&] {
              with_marker_order(motion, {"A", "B"}, "u.bvh");
            }),
            "u.bvh: marker \"C\" is not one of the corpus's markers");
  EXPECT_EQ(error_of([&] {
              with_marker_order(motion, {"A", "B", "C", "D"}, "u.bvh");
            }),
            "u.bvh: no marker \"D\", which the corpus's marker list names");
}

}  // namespace
}  // namespace lasyn
