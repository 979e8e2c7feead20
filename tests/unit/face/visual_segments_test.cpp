#include "face/visual_segments.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"

namespace lasyn {
namespace {

using ::testing::ElementsAre;

// Posteriors that put all mass on each frame's own class.
Eigen::MatrixXd one_hot(const std::vector<int>& classes) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(classes.size()), 3);
  for (std::size_t t = 0; t < classes.size(); ++t) p(static_cast<Eigen::Index>(t), classes[t]) = 1;
  return p;
}

std::vector<int> repeat(std::initializer_list<std::pair<int, int>> runs) {
  std::vector<int> classes;
  for (const auto& [visual_class, count] : runs) classes.insert(classes.end(), count, visual_class);
  return classes;
}

std::vector<int> expand(const std::vector<ClassSegment>& segments) {
  std::vector<int> classes;
  for (const ClassSegment& s : segments) classes.insert(classes.end(), s.frames(), s.visual_class);
  return classes;
}

TEST(VisualSegments, RunsLongEnoughAreKeptAsTheyAre) {
  const std::vector<int> classes = repeat({{0, 12}, {1, 10}, {2, 30}, {1, 11}, {0, 10}});
  const auto segments = class_segments(classes, one_hot(classes), 10);
  ASSERT_EQ(segments.size(), 5u);
  EXPECT_EQ(segments[2].begin, 22);
  EXPECT_EQ(segments[2].end, 52);
  EXPECT_EQ(expand(segments), classes);
}

TEST(VisualSegments, AShortRunBetweenEqualNeighboursJoinsThem) {
  const std::vector<int> classes = repeat({{2, 20}, {1, 3}, {2, 20}});
  const auto segments = class_segments(classes, one_hot(classes), 10);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].visual_class, 2);
  EXPECT_EQ(segments[0].frames(), 43);
}

TEST(VisualSegments, AShortRunBetweenDifferentClassesGoesWhereItsPosteriorsLean) {
  std::vector<int> classes = repeat({{0, 20}, {1, 4}, {2, 20}});
  Eigen::MatrixXd p = one_hot(classes);
  for (int t = 20; t < 24; ++t) p.row(t) << 0.1, 0.5, 0.4;  // B, but L before N
  auto segments = class_segments(classes, p, 10);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].end, 20);
  EXPECT_EQ(segments[1].visual_class, 2);
  EXPECT_EQ(segments[1].begin, 20);
  for (int t = 20; t < 24; ++t) p.row(t) << 0.4, 0.5, 0.1;
  segments = class_segments(classes, p, 10);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].end, 24);
}

TEST(VisualSegments, ShortRunsAtTheEdgesJoinTheirOnlyNeighbour) {
  const std::vector<int> classes = repeat({{1, 2}, {0, 30}, {2, 5}});
  const auto segments = class_segments(classes, one_hot(classes), 10);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].visual_class, 0);
  EXPECT_EQ(segments[0].frames(), 37);
}

TEST(VisualSegments, TheShortestRunIsAbsorbedFirst) {
  // The 1-frame L run goes first (into B, with both B runs joining), leaving a 9-frame B run
  // that is still short and goes to the neighbour its posteriors favour.
  const std::vector<int> classes = repeat({{0, 20}, {1, 4}, {2, 1}, {1, 4}, {0, 20}});
  const auto segments = class_segments(classes, one_hot(classes), 10);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].visual_class, 0);
}

TEST(VisualSegments, AnUtteranceShorterThanTheMinimumIsOneSegment) {
  const std::vector<int> classes = repeat({{0, 3}, {2, 4}});
  const auto segments = class_segments(classes, one_hot(classes), 10);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].frames(), 7);
  EXPECT_TRUE(class_segments({}, Eigen::MatrixXd(0, 3), 10).empty());
}

TEST(VisualSegments, LabelsSpanWholeFramesInHtkUnits) {
  const std::vector<ClassSegment> segments{{0, 12, 0}, {12, 40, 2}};
  EXPECT_THAT(segment_labels(segments, 100),
              ElementsAre(Label{0, 1200000, "N", {}}, Label{1200000, 4000000, "L", {}}));
}

TEST(VisualSegments, FrameClassesInvertSegmentLabels) {
  const std::vector<int> classes = repeat({{0, 13}, {1, 27}, {2, 31}, {1, 9}});
  for (const double rate : {100.0, 120.0, 29.97}) {
    const auto labels = segment_labels(class_segments(classes, one_hot(classes), 1), rate);
    EXPECT_EQ(frame_classes(labels, static_cast<int>(classes.size()), rate, "x.lab"), classes)
        << rate;
  }
}

TEST(VisualSegments, FramesOutsideEveryLabelAreUnclassified) {
  const std::vector<Label> labels{{100000, 300000, "B", {}}, {900000, 99999999999, "L", {}}};
  EXPECT_THAT(frame_classes(labels, 12, 100, "x.lab"),
              ElementsAre(-1, 1, 1, -1, -1, -1, -1, -1, -1, 2, 2, 2));
}

TEST(VisualSegments, OtherLabelNamesAreErrors) {
  try {
    frame_classes({{0, 100000, "smile", {}}}, 10, 100, "truth/visual/a.lab");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "truth/visual/a.lab: visual class \"smile\" is not N, B or L");
  }
}

}  // namespace
}  // namespace lasyn
