#include "analysis/screening.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/error.hpp"
#include "statistics/pearson_correlation.hpp"

namespace lasyn {

namespace {

// Fewer shared points than this and a correlation says nothing about a participant.
constexpr int kMinCorrelationPoints = 5;

using RatingsByParticipant = std::map<std::string, std::vector<const Rating*>>;
using Failures = std::map<std::string, std::string>;  // participant -> why

std::vector<Rating> drop_single_ratings(const std::vector<Rating>& ratings,
                                        const ScreeningRules& rules,
                                        std::vector<ScreeningEntry>& entries) {
  std::map<std::pair<std::string, std::string>, int> dropped;  // (participant, rule) -> count
  std::vector<Rating> test;
  for (const Rating& r : ratings) {
    if (r.kind != "test") continue;
    if (rules.not_ended && r.ended && !*r.ended)
      ++dropped[{r.participant, "not-ended"}];
    else if (rules.fast && r.seconds_to_rate && *r.seconds_to_rate < *rules.fast)
      ++dropped[{r.participant, "fast"}];
    else
      test.push_back(r);
  }
  for (const auto& [key, count] : dropped)
    entries.push_back({key.first, key.second, count, false,
                       key.second == "fast"
                           ? fmt::format("{} ratings within {} s of the end", count, *rules.fast)
                           : fmt::format("{} ratings of videos not played to the end", count)});
  return test;
}

void quality_failures(const std::vector<ParticipantRecord>& participants, const std::string& check,
                      Failures& failed) {
  for (const auto& p : participants)
    if (std::count(p.quality_failures.begin(), p.quality_failures.end(), check))
      failed.emplace(p.participant, "failed the " + check + " check");
}

void straightlining(const RatingsByParticipant& by_participant, double threshold,
                    Failures& failed) {
  for (const auto& [participant, ratings] : by_participant) {
    std::map<std::string, std::pair<int, std::pair<double, double>>> sums;  // n, Σx, Σx²
    for (const Rating* r : ratings) {
      auto& [n, s] = sums[r->question];
      ++n;
      s.first += r->score;
      s.second += r->score * r->score;
    }
    for (const auto& [question, sum] : sums) {
      const double n = sum.first, mean = sum.second.first / n;
      const double variance = sum.second.second / n - mean * mean;  // as the study's check
      if (sum.first > 1 && variance < threshold) {
        failed.emplace(participant, fmt::format("{}: variance {:.3f} over {} videos", question,
                                                variance, sum.first));
        break;
      }
    }
  }
}

// The participant's scores against reference scores of the same keys.
void correlation_rule(const std::string& participant, std::vector<double> own,
                      std::vector<double> reference, double threshold, const char* what,
                      Failures& failed) {
  if (int(own.size()) < kMinCorrelationPoints) return;
  const Correlation c = pearson_correlation(own, reference, 0.95);
  // A participant constant over the points (r undefined) agrees with nothing.
  if (!(c.r >= threshold))
    failed.emplace(participant, fmt::format("r = {:.3f} over {} {}", c.r, c.n, what));
}

// VQEG's rule with a per-video MOS: on a design where each video is rated by few, the
// participant's own score would dominate it, so the reference leaves them out.
void video_correlation(const std::vector<Rating>& test, const RatingsByParticipant& by_participant,
                       double threshold, Failures& failed) {
  std::map<std::pair<std::string, std::string>, std::pair<int, double>> sums;
  for (const Rating& r : test) {
    auto& [n, s] = sums[{r.video, r.question}];
    ++n;
    s += r.score;
  }
  for (const auto& [participant, ratings] : by_participant) {
    std::vector<double> own, others;
    for (const Rating* r : ratings) {
      const auto& [n, s] = sums.at({r->video, r->question});
      if (n < 2) continue;
      own.push_back(r->score);
      others.push_back((s - r->score) / (n - 1));
    }
    correlation_rule(participant, own, others, threshold, "scores shared with others", failed);
  }
}

// VQEG's rule with the mean per condition and question (everyone's, as VQEG's MOS includes the
// viewer) against the participant's own means.
void condition_correlation(const std::vector<Rating>& test,
                           const RatingsByParticipant& by_participant, double threshold,
                           Failures& failed) {
  using Cell = std::pair<std::string, std::string>;
  const auto means = [](const auto& ratings) {
    std::map<Cell, std::pair<int, double>> sums;
    for (const auto& r : ratings) {
      const Rating& rating = *r;
      auto& [n, s] = sums[{rating.condition, rating.question}];
      ++n;
      s += rating.score;
    }
    return sums;
  };
  std::vector<const Rating*> all;
  for (const Rating& r : test) all.push_back(&r);
  const auto everyone = means(all);
  for (const auto& [participant, ratings] : by_participant) {
    std::vector<double> own, reference;
    for (const auto& [cell, sum] : means(ratings)) {
      own.push_back(sum.second / sum.first);
      const auto& [n, s] = everyone.at(cell);
      reference.push_back(s / n);
    }
    correlation_rule(participant, own, reference, threshold, "condition and question means",
                     failed);
  }
}

// Each participant-level rule, in the order they are reported.
std::vector<std::pair<std::string, Failures>> participant_rules(
    const std::vector<Rating>& test,
    const std::optional<std::vector<ParticipantRecord>>& participants,
    const ScreeningRules& rules) {
  RatingsByParticipant by_participant;
  for (const Rating& r : test) by_participant[r.participant].push_back(&r);
  std::vector<std::pair<std::string, Failures>> failures;
  for (const char* check : {"trapping", "gold"}) {
    if (!(check == std::string("trapping") ? rules.trapping : rules.gold)) continue;
    if (!participants)
      throw Error(
          fmt::format("--exclude {} needs the participants' quality checks: give "
                      "--participants participants.csv (or --study)",
                      check));
    quality_failures(*participants, check, failures.emplace_back(check, Failures()).second);
  }
  if (rules.straightlining)
    straightlining(by_participant, *rules.straightlining,
                   failures.emplace_back("straightlining", Failures()).second);
  if (rules.video_correlation)
    video_correlation(test, by_participant, *rules.video_correlation,
                      failures.emplace_back("video-correlation", Failures()).second);
  if (rules.condition_correlation)
    condition_correlation(test, by_participant, *rules.condition_correlation,
                          failures.emplace_back("condition-correlation", Failures()).second);
  return failures;
}

}  // namespace

ScreeningResult screen_ratings(const std::vector<Rating>& ratings,
                               const std::optional<std::vector<ParticipantRecord>>& participants,
                               const ScreeningRules& rules) {
  ScreeningResult result;
  const std::vector<Rating> test = drop_single_ratings(ratings, rules, result.entries);
  std::map<std::string, int> test_ratings;
  for (const Rating& r : test) ++test_ratings[r.participant];
  std::set<std::string> excluded;
  for (const auto& [rule, failed] : participant_rules(test, participants, rules))
    for (const auto& [participant, detail] : failed) {
      result.entries.push_back({participant, rule, test_ratings[participant], true, detail});
      excluded.insert(participant);
    }
  for (const Rating& r : test)
    if (!excluded.count(r.participant)) result.kept.push_back(r);
  return result;
}

}  // namespace lasyn
