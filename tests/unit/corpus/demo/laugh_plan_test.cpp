#include "corpus/demo/laugh_plan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

namespace lasyn {
namespace {

bool on_grid(double t, double step) { return std::abs(t / step - std::round(t / step)) < 1e-6; }

std::vector<LaughPlan> default_corpus_plans() {
  Rng rng(1);
  const std::vector<UtteranceKind> kinds = plan_corpus_kinds(251, rng);
  std::vector<LaughPlan> plans;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    Rng utterance = rng.fork(i);
    plans.push_back(plan_laugh("laugh_" + std::to_string(i), kinds[i], utterance));
  }
  return plans;
}

TEST(LaughPlan, KindsMatchTheAvLasynCounts) {
  Rng rng(7);
  const std::vector<UtteranceKind> kinds = plan_corpus_kinds(251, rng);
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), UtteranceKind::SmileOnly), 46);
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), UtteranceKind::NoNeutral), 15);
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), UtteranceKind::Full), 190);
  Rng small(7);
  const std::vector<UtteranceKind> ten = plan_corpus_kinds(10, small);
  EXPECT_EQ(std::count(ten.begin(), ten.end(), UtteranceKind::SmileOnly), 2);
  EXPECT_EQ(std::count(ten.begin(), ten.end(), UtteranceKind::NoNeutral), 1);
}

TEST(LaughPlan, SegmentsAreContiguousAndOnTheirGrids) {
  for (const LaughPlan& plan : default_corpus_plans()) {
    ASSERT_FALSE(plan.phones.empty());
    ASSERT_FALSE(plan.visual.empty());
    EXPECT_TRUE(on_grid(plan.duration, 0.01)) << plan.name;
    EXPECT_DOUBLE_EQ(plan.phones.front().start, 0.0);
    EXPECT_DOUBLE_EQ(plan.phones.back().end, plan.duration);
    EXPECT_DOUBLE_EQ(plan.visual.front().start, 0.0);
    EXPECT_DOUBLE_EQ(plan.visual.back().end, plan.duration);
    for (std::size_t i = 0; i < plan.phones.size(); ++i) {
      const PlannedPhone& p = plan.phones[i];
      EXPECT_GT(p.end - p.start, 0.015) << plan.name << " phone " << i;
      EXPECT_TRUE(on_grid(p.end, 0.001)) << plan.name;
      if (i > 0) {
        EXPECT_DOUBLE_EQ(p.start, plan.phones[i - 1].end) << plan.name;
        EXPECT_FALSE(p.phone == Phone::Sil && plan.phones[i - 1].phone == Phone::Sil);
      }
      if (is_voiced(p.phone)) {
        EXPECT_GE(p.f0_end, 140.0);
        EXPECT_LE(p.f0_start, 600.0);
      }
    }
    for (std::size_t i = 0; i < plan.visual.size(); ++i) {
      const VisualSegment& s = plan.visual[i];
      EXPECT_GE(s.end - s.start, 0.2) << plan.name << " segment " << i;
      EXPECT_TRUE(on_grid(s.end, 0.01)) << plan.name;
      if (i > 0) {
        EXPECT_DOUBLE_EQ(s.start, plan.visual[i - 1].end);
        EXPECT_NE(s.visual_class, plan.visual[i - 1].visual_class);
      }
    }
  }
}

TEST(LaughPlan, ClassesFollowTheUtteranceKind) {
  for (const LaughPlan& plan : default_corpus_plans()) {
    std::set<VisualClass> classes;
    for (const VisualSegment& s : plan.visual) classes.insert(s.visual_class);
    switch (plan.kind) {
      case UtteranceKind::Full: EXPECT_EQ(classes.size(), 3u) << plan.name; break;
      case UtteranceKind::SmileOnly:
        EXPECT_EQ(classes, (std::set{VisualClass::N, VisualClass::B})) << plan.name;
        EXPECT_EQ(plan.audible_duration(), 0.0);
        break;
      case UtteranceKind::NoNeutral:
        EXPECT_EQ(classes, (std::set{VisualClass::B, VisualClass::L})) << plan.name;
        break;
    }
  }
}

TEST(LaughPlan, SoundFallsInsideTheOpenMouthAndTheSmileComesFirst) {
  for (const LaughPlan& plan : default_corpus_plans()) {
    for (const PlannedPhone& p : plan.phones) {
      if (p.phone == Phone::Sil) continue;
      EXPECT_EQ(plan.class_at(p.start), VisualClass::L) << plan.name << " at " << p.start;
      EXPECT_EQ(plan.class_at(p.end - 1e-6), VisualClass::L) << plan.name << " at " << p.end;
    }
    if (plan.kind == UtteranceKind::Full) {
      EXPECT_EQ(plan.visual.front().visual_class, VisualClass::N);
      EXPECT_EQ(plan.visual.back().visual_class, VisualClass::N);
    }
  }
}

TEST(LaughPlan, DefaultCorpusMatchesPublishedStatistics) {
  double visual = 0, audible = 0, syllables = 0, syllable_time = 0;
  for (const LaughPlan& plan : default_corpus_plans()) {
    visual += plan.duration;
    audible += plan.audible_duration();
    for (const PlannedBout& b : plan.bouts) {
      syllables += b.syllable_count;
      const PlannedSyllable& last = plan.syllables[b.first_syllable + b.syllable_count - 1];
      syllable_time += last.end - b.start;
    }
  }
  // AV-LASYN: 48 minutes of visual and 13 minutes of audible laughter in 251 utterances.
  std::printf("visual %.2f min, audible %.2f min\n", visual / 60, audible / 60);
  EXPECT_NEAR(visual / 60, 48, 2.5);
  EXPECT_NEAR(audible / 60, 13, 1.0);
  const double rate = syllables / syllable_time;
  EXPECT_GT(rate, 4.0);
  EXPECT_LT(rate, 6.0);
}

TEST(LaughPlan, F0FollowsThePhones) {
  Rng rng(3);
  const LaughPlan plan = plan_laugh("x", UtteranceKind::Full, rng);
  for (const PlannedPhone& p : plan.phones) {
    const double mid = 0.5 * (p.start + p.end);
    if (is_voiced(p.phone)) {
      EXPECT_NEAR(plan.f0_at(p.start), p.f0_start, 1e-9);
      EXPECT_NEAR(plan.f0_at(mid), std::sqrt(p.f0_start * p.f0_end), 1e-6);
    } else {
      EXPECT_EQ(plan.f0_at(mid), 0.0);
    }
  }
  EXPECT_EQ(plan.f0_at(-1.0), 0.0);
  EXPECT_EQ(plan.f0_at(plan.duration + 1.0), 0.0);
}

TEST(LaughPlan, SameSeedSamePlan) {
  Rng a(11), b(11), c(12);
  const LaughPlan pa = plan_laugh("x", UtteranceKind::Full, a);
  const LaughPlan pb = plan_laugh("x", UtteranceKind::Full, b);
  const LaughPlan pc = plan_laugh("x", UtteranceKind::Full, c);
  ASSERT_EQ(pa.phones.size(), pb.phones.size());
  for (std::size_t i = 0; i < pa.phones.size(); ++i) EXPECT_EQ(pa.phones[i].end, pb.phones[i].end);
  EXPECT_NE(pa.duration, pc.duration);
}

}  // namespace
}  // namespace lasyn
