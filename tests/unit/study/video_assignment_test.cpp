#include "study/video_assignment.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/error.hpp"

namespace lasyn {
namespace {

// The paper's 760 videos: 190 laughs x 4 conditions.
std::vector<AssignableVideo> paper_pool(int laughs = 190) {
  std::vector<AssignableVideo> pool;
  for (int laugh = 0; laugh < laughs; ++laugh) {
    for (const char* c : {"C1", "C2", "C3", "C4"})
      pool.push_back({c, "laugh_" + std::to_string(laugh)});
  }
  return pool;
}

std::map<std::string, int> per_condition(const std::vector<AssignableVideo>& pool,
                                         const std::vector<std::size_t>& drawn) {
  std::map<std::string, int> counts;
  for (const std::size_t i : drawn) ++counts[pool[i].condition];
  return counts;
}

// Draws for `participants` one after another, each draw counting the earlier ones.
std::vector<int> simulate(AssignmentRule rule, int participants, std::uint64_t seed) {
  std::vector<AssignableVideo> pool = paper_pool();
  AssignmentDesign design;
  design.rule = rule;
  for (int p = 0; p < participants; ++p) {
    Rng rng = Rng(seed).fork(p);
    for (const std::size_t i : draw_videos(pool, 27, design, rng)) ++pool[i].assignments;
  }
  std::vector<int> counts;
  for (const AssignableVideo& v : pool) counts.push_back(v.assignments);
  return counts;
}

TEST(VideoAssignment, BalancedDrawsDistinctVideosWithConditionsSevenSevenSevenSix) {
  const std::vector<AssignableVideo> pool = paper_pool();
  Rng rng(7);
  const std::vector<std::size_t> drawn = draw_videos(pool, 27, AssignmentDesign{}, rng);
  ASSERT_EQ(drawn.size(), 27u);
  EXPECT_EQ(std::set<std::size_t>(drawn.begin(), drawn.end()).size(), 27u);
  std::vector<int> counts;
  for (const auto& [condition, n] : per_condition(pool, drawn)) counts.push_back(n);
  std::sort(counts.begin(), counts.end());
  EXPECT_EQ(counts, (std::vector<int>{6, 7, 7, 7}));
}

TEST(VideoAssignment, TheShortConditionTakesTurns) {
  std::vector<AssignableVideo> pool = paper_pool();
  std::map<std::string, int> short_of;
  for (int p = 0; p < 4; ++p) {
    Rng rng = Rng(3).fork(p);
    const std::vector<std::size_t> drawn = draw_videos(pool, 27, AssignmentDesign{}, rng);
    for (const auto& [condition, n] : per_condition(pool, drawn)) short_of[condition] += n == 6;
    for (const std::size_t i : drawn) ++pool[i].assignments;
  }
  for (const char* c : {"C1", "C2", "C3", "C4"}) EXPECT_EQ(short_of[c], 1) << c;
}

TEST(VideoAssignment, TheLeastAssignedComeFirst) {
  std::vector<AssignableVideo> pool = paper_pool(10);
  for (std::size_t i = 0; i < 20; ++i) pool[i].assignments = 3;  // half the laughs are well covered
  Rng rng(1);
  for (const std::size_t i : draw_videos(pool, 20, AssignmentDesign{}, rng))
    EXPECT_EQ(pool[i].assignments, 0);
}

TEST(VideoAssignment, TheSameSeedDrawsTheSameVideos) {
  const std::vector<AssignableVideo> pool = paper_pool();
  for (const AssignmentRule rule : {AssignmentRule::balanced, AssignmentRule::random}) {
    AssignmentDesign design;
    design.rule = rule;
    Rng a(11), b(11), c(12);
    const auto first = draw_videos(pool, 27, design, a);
    EXPECT_EQ(first, draw_videos(pool, 27, design, b));
    EXPECT_NE(first, draw_videos(pool, 27, design, c));
  }
}

TEST(VideoAssignment, BalancedSpreadsTheRatingsEvenlyAndRandomDoesNot) {
  // 46 participants x 27 = 1242 ratings over 760 videos: 1 or 2 each when balanced.
  const std::vector<int> balanced = simulate(AssignmentRule::balanced, 46, 5);
  EXPECT_EQ(*std::min_element(balanced.begin(), balanced.end()), 1);
  EXPECT_EQ(*std::max_element(balanced.begin(), balanced.end()), 2);
  const std::vector<int> random = simulate(AssignmentRule::random, 46, 5);
  EXPECT_EQ(*std::min_element(random.begin(), random.end()), 0);
  EXPECT_GE(*std::max_element(random.begin(), random.end()), 4);
}

TEST(VideoAssignment, OneConditionPerLaugh) {
  const std::vector<AssignableVideo> pool = paper_pool();
  for (const AssignmentRule rule : {AssignmentRule::balanced, AssignmentRule::random}) {
    AssignmentDesign design;
    design.rule = rule;
    design.one_condition_per_laugh = true;
    Rng rng(2);
    std::set<std::string> laughs;
    for (const std::size_t i : draw_videos(pool, 27, design, rng))
      EXPECT_TRUE(laughs.insert(pool[i].utterance).second);
    EXPECT_EQ(laughs.size(), 27u);
  }
}

TEST(VideoAssignment, TooFewVideosIsAnError) {
  AssignmentDesign design;
  design.one_condition_per_laugh = true;
  Rng rng(1);
  try {
    draw_videos(paper_pool(9), 27, design, rng);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr(
                              "cannot give 27 videos to a participant: only 9 of its 36 videos "
                              "can be drawn together with one condition per laugh"));
  }
}

TEST(VideoAssignment, AConditionWithFewVideosLeavesItsShareToTheOthers) {
  std::vector<AssignableVideo> pool;
  int c4 = 0;
  for (const AssignableVideo& v : paper_pool(10)) {
    if (v.condition != "C4" || c4++ < 2) pool.push_back(v);  // two C4 videos only
  }
  Rng rng(4);
  const auto counts = per_condition(pool, draw_videos(pool, 27, AssignmentDesign{}, rng));
  EXPECT_EQ(counts.at("C4"), 2);
  EXPECT_EQ(counts.at("C1") + counts.at("C2") + counts.at("C3"), 25);
}

}  // namespace
}  // namespace lasyn
