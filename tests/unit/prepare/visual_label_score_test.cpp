#include "prepare/visual_label_score.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace lasyn {
namespace {

using ::testing::ElementsAre;

TEST(VisualLabelScore, CountsFramesByReferenceAndFoundClass) {
  VisualLabelScore score;
  score.add({0, 0, 1, 1, 2, 2, -1}, {0, 1, 1, 1, 2, 0, 2}, 100);
  EXPECT_EQ(score.frames(), 6u);  // the unclassified frame does not count
  EXPECT_EQ(score.confusion[0][0], 1u);
  EXPECT_EQ(score.confusion[0][1], 1u);
  EXPECT_EQ(score.confusion[1][1], 2u);
  EXPECT_EQ(score.confusion[2][2], 1u);
  EXPECT_EQ(score.confusion[2][0], 1u);
  EXPECT_DOUBLE_EQ(score.agreement(), 4.0 / 6);
}

TEST(VisualLabelScore, MeasuresEachReferenceBoundaryToTheNearestFoundOne) {
  std::vector<int> reference(100, 0), found(100, 0);
  std::fill(reference.begin() + 30, reference.begin() + 70, 2);  // boundaries at 30 and 70
  std::fill(found.begin() + 33, found.begin() + 58, 2);          // at 33 and 58
  VisualLabelScore score;
  score.add(reference, found, 100);
  EXPECT_THAT(score.boundary_offsets, ElementsAre(0.03, 0.12));
  EXPECT_EQ(score.reference_boundaries, 2u);
  EXPECT_EQ(score.found_boundaries, 2u);
  EXPECT_DOUBLE_EQ(score.boundaries_within(0.1), 0.5);
  EXPECT_DOUBLE_EQ(score.boundaries_within(0.12), 1.0);
}

TEST(VisualLabelScore, BoundariesWithoutAnyFoundOneCountAsMissed) {
  std::vector<int> reference(50, 1), found(50, 1);
  reference[40] = 2;
  VisualLabelScore score;
  score.add(reference, found, 100);
  EXPECT_EQ(score.reference_boundaries, 2u);
  EXPECT_EQ(score.unmatched_boundaries, 2u);
  EXPECT_TRUE(score.boundary_offsets.empty());
  EXPECT_DOUBLE_EQ(score.boundaries_within(1.0), 0.0);
}

}  // namespace
}  // namespace lasyn
