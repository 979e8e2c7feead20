#include "analysis/power_analysis.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/test_stimuli.hpp"

namespace lasyn {
namespace {

using testing::HasSubstr;

std::vector<AssignableVideo> pool_of(int laughs) {
  std::vector<AssignableVideo> pool;
  for (int laugh = 0; laugh < laughs; ++laugh)
    for (const char* c : {"C1", "C2", "C3", "C4"}) pool.push_back({c, std::to_string(laugh)});
  return pool;
}

PowerOptions options(std::vector<int> participants, int replicates, RatingEffects effects) {
  PowerOptions o;
  o.videos = pool_of(40);
  o.participants = std::move(participants);
  o.replicates = replicates;
  o.model.effects = std::move(effects);
  return o;
}

const PowerCount& find(const PowerResult& r, int participants, const std::string& analysis,
                       const std::string& question, const std::string& pair) {
  for (const PowerCount& c : r.counts)
    if (c.participants == participants && c.analysis == analysis && c.question == question &&
        c.pair == pair)
      return c;
  throw std::runtime_error("no such count");
}

TEST(ParticipantCounts, RangesListsAndSingleCounts) {
  EXPECT_EQ(parse_participant_counts("10:100:10"),
            (std::vector<int>{10, 20, 30, 40, 50, 60, 70, 80, 90, 100}));
  EXPECT_EQ(parse_participant_counts("10:25:10"), (std::vector<int>{10, 20}));
  EXPECT_EQ(parse_participant_counts("46"), (std::vector<int>{46}));
  EXPECT_EQ(parse_participant_counts("46,10,46"), (std::vector<int>{10, 46}));
  for (const char* bad : {"", "0", "-5", "a", "10:5:1", "10:20", "1:2:3:4", "10:100:0", "1,,2",
                          "10:100:10,5", "1000000", "1:100000:1x"}) {
    try {
      parse_participant_counts(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), testing::StartsWith("--participants")) << bad;
    }
  }
  EXPECT_THROW(parse_participant_counts("1:100000:1"), Error);  // more than 1000 counts
}

TEST(PowerPool, TheStimuliBesideTrainingAndGoldVideos) {
  const testing_support::ScratchDir dir("power_pool");
  testing_support::write_test_stimuli(dir.path(), 5);
  StudyDesign design = default_study_design();
  EXPECT_EQ(power_pool(dir.path(), design).size(), 20u);
  design.training = {{"C1", "laugh_001"}, {"C2", "laugh_001"}};
  design.gold = {{{"C4", "laugh_005"}, 0, 1}};
  const std::vector<AssignableVideo> pool = power_pool(dir.path(), design);
  EXPECT_EQ(pool.size(), 17u);
  for (const AssignableVideo& v : pool)
    EXPECT_FALSE(v.utterance == "laugh_001" && (v.condition == "C1" || v.condition == "C2"));
  design.training = {{"C1", "laugh_099"}};
  EXPECT_THROW(power_pool(dir.path(), design), Error);
  EXPECT_THROW(power_pool(dir / "missing", design), Error);
}

TEST(PowerPool, PlannedLaughsTimesTheFourConditions) {
  StudyDesign design = default_study_design();
  const std::vector<AssignableVideo> pool = planned_pool(190, design);
  ASSERT_EQ(pool.size(), 760u);
  EXPECT_EQ(pool.front().utterance, "laugh_001");
  EXPECT_EQ(pool.back().utterance, "laugh_190");
  EXPECT_EQ(pool.back().condition, "C4");
  EXPECT_THROW(planned_pool(0, design), Error);
  design.gold = {{{"C4", "laugh_005"}, 0, 1}};
  EXPECT_THROW(planned_pool(10, design), Error);
}

TEST(PowerAnalysis, RefusesBadOptionsNamingThem) {
  PowerOptions o = options({10}, 0, default_rating_effects());
  EXPECT_THROW(run_power_analysis(o), Error);
  o.replicates = 1;
  o.confidence = 1;
  EXPECT_THROW(run_power_analysis(o), Error);
  o.confidence = 0.99;
  o.model.effects.erase("C4");
  try {
    run_power_analysis(o);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no effect for condition C4"));
  }
  o = options({1}, 1, default_rating_effects());
  o.design.videos_per_participant = 500;  // more than the pool
  EXPECT_THROW(run_power_analysis(o), Error);
}

// No difference between the conditions: each question's tests are at 99 % family-wise, so
// over 200 replicates a pair (and any pair) comes out significant about twice. Binomial(200,
// 0.01) exceeds 8 with probability 2e-4: more would mean the tests are not at their level.
TEST(PowerAnalysis, WithoutEffectsTheTestsRejectAtTheirLevel) {
  PowerOptions o = options({20}, 200, {{"C1", 2}, {"C2", 2}, {"C3", 2}, {"C4", 2}});
  o.design.questions.resize(1);  // the others would repeat it
  const PowerResult r = run_power_analysis(o);
  int any_total = 0;
  for (const PowerCount& c : r.counts) {
    EXPECT_EQ(c.replicates, 200);
    EXPECT_LE(c.significant, 8) << c.analysis << " " << c.question << " " << c.pair;
    if (c.pair == "all") {
      EXPECT_EQ(c.significant, 0);
    }
    if (c.pair == "any") any_total += c.significant;
  }
  // Over the 2 analyses, 400 family-wise chances at 1 %: about 4, and P(more than 12) < 1e-3.
  EXPECT_LE(any_total, 12);
  EXPECT_EQ(r.unconverged, 0);
}

TEST(PowerAnalysis, LargeEffectsAreFoundAlways) {
  const PowerResult r =
      run_power_analysis(options({20}, 40, {{"C1", 3.5}, {"C2", 2.5}, {"C3", 1.5}, {"C4", 0.5}}));
  for (const char* analysis : {"tukey_hsd", "mixed_model"}) {
    for (const char* q : {"Q1", "Q2", "Q3"})
      EXPECT_EQ(find(r, 20, analysis, q, "all").significant, 40) << analysis << " " << q;
  }
}

TEST(PowerAnalysis, PowerGrowsWithParticipantsForThePapersEffects) {
  PowerOptions o = options({4, 12, 36}, 60, default_rating_effects());
  o.design.questions.resize(1);
  const PowerResult r = run_power_analysis(o);
  for (const char* analysis : {"tukey_hsd", "mixed_model"}) {
    const int low = find(r, 4, analysis, "Q1", "all").significant,
              mid = find(r, 12, analysis, "Q1", "all").significant,
              high = find(r, 36, analysis, "Q1", "all").significant;
    EXPECT_LT(low, mid) << analysis;
    EXPECT_LE(mid, high) << analysis;
    // C1-C3 (0.5 apart) is found more often than C2-C4 (0.4) is.
    EXPECT_GE(find(r, 12, analysis, "Q1", "C1-C3").significant,
              find(r, 12, analysis, "Q1", "C2-C4").significant);
    // C1-C4 (1.7 apart) is never missed at 12 participants.
    EXPECT_EQ(find(r, 12, analysis, "Q1", "C1-C4").significant, 60);
  }
}

TEST(PowerAnalysis, TheSameResultOnOneThreadAndOnTwo) {
  const PowerOptions o = options({6, 15}, 24, default_rating_effects());
  std::string one, two;
  {
    const ThreadLimit limit(1);
    one = power_csv(run_power_analysis(o));
  }
  {
    const ThreadLimit limit(2);
    two = power_csv(run_power_analysis(o));
  }
  EXPECT_EQ(one, two);
}

TEST(PowerAnalysis, CsvRowsAndThePowerCurve) {
  const PowerResult r = run_power_analysis(options({5, 10}, 4, default_rating_effects()));
  const std::string csv = power_csv(r);
  // 2 counts x 3 questions x 2 analyses x (6 pairs, all, any), and the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 * 3 * 2 * 8 + 1);
  EXPECT_THAT(csv, testing::StartsWith("participants,analysis,question,pair,significant,"
                                       "replicates,power,low95,high95\n"));
  EXPECT_THAT(csv, HasSubstr("\n10,mixed_model,Q3,C3-C4,"));
  const std::string svg = power_svg(r);
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("Tukey HSD"));
  EXPECT_THAT(format_power_summary(r), HasSubstr("10 participants: Q1 "));
}

}  // namespace
}  // namespace lasyn
