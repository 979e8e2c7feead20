#include "analysis/study_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace lasyn {

namespace {

// The design's questions that have ratings; an Error for a rating the design cannot place.
std::vector<RatingQuestion> rated_questions(const std::vector<Rating>& ratings,
                                            const std::vector<RatingQuestion>& design) {
  std::set<std::string> rated;
  for (const Rating& r : ratings) {
    const auto q = std::find_if(design.begin(), design.end(),
                                [&r](const RatingQuestion& d) { return d.id == r.question; });
    if (q == design.end())
      throw Error(fmt::format("ratings: question '{}' is not in the design", r.question));
    if (r.score < q->min || r.score > q->max)
      throw Error(fmt::format("ratings: participant {} scored {} on {}, outside its scale {}..{}",
                              r.participant, r.score, r.question, q->min, q->max));
    rated.insert(r.question);
  }
  std::vector<RatingQuestion> questions;
  for (const auto& q : design)
    if (rated.count(q.id)) questions.push_back(q);
  return questions;
}

template <class Key>
std::vector<std::string> sorted_keys(const std::vector<Rating>& ratings, Key key) {
  std::set<std::string> keys;
  for (const Rating& r : ratings) keys.insert(key(r));
  return {keys.begin(), keys.end()};
}

std::vector<std::vector<ScoreSummary>> condition_means(const StudyAnalysis& a,
                                                       const std::vector<Rating>& ratings) {
  std::map<std::pair<std::string, std::string>, std::vector<double>> scores;
  for (const Rating& r : ratings) scores[{r.question, r.condition}].push_back(r.score);
  std::vector<std::vector<ScoreSummary>> means;
  for (const auto& q : a.questions) {
    auto& row = means.emplace_back();
    for (const auto& c : a.conditions) {
      const auto it = scores.find({q.id, c});
      if (it == scores.end())
        throw Error(fmt::format("ratings: condition {} has no rating on {}", c, q.id));
      row.push_back(summarize_scores(it->second, a.options.interval_confidence, q.min, q.max));
    }
  }
  return means;
}

// Over all ratings: the scores one participant gave one video on two questions make a pair.
std::vector<QuestionCorrelation> question_correlations(const StudyAnalysis& a,
                                                       const std::vector<Rating>& ratings) {
  std::map<std::pair<std::string, std::string>, std::map<std::string, double>> by_video;
  for (const Rating& r : ratings) by_video[{r.participant, r.video}][r.question] = r.score;
  std::vector<QuestionCorrelation> correlations;
  for (std::size_t i = 0; i < a.questions.size(); ++i)
    for (std::size_t j = i + 1; j < a.questions.size(); ++j) {
      const std::string &qa = a.questions[i].id, &qb = a.questions[j].id;
      std::vector<double> x, y;
      for (const auto& [key, scores] : by_video)
        if (scores.count(qa) && scores.count(qb)) {
          x.push_back(scores.at(qa));
          y.push_back(scores.at(qb));
        }
      if (x.size() >= 3)
        correlations.push_back({qa, qb, pearson_correlation(x, y, a.options.interval_confidence)});
    }
  return correlations;
}

// One condition per laugh per participant lets the laugh stand for the item, its effect then
// shared by the laugh's four videos; otherwise each video is its own item.
bool one_condition_per_laugh(const std::vector<Rating>& ratings) {
  std::map<std::pair<std::string, std::string>, std::string> seen;  // (participant, laugh)
  for (const Rating& r : ratings) {
    if (r.utterance.empty()) return false;
    const auto [it, inserted] = seen.emplace(std::pair(r.participant, r.utterance), r.condition);
    if (!inserted && it->second != r.condition) return false;
  }
  return true;
}

std::map<std::string, int> indices(const std::vector<std::string>& keys) {
  std::map<std::string, int> result;
  for (const auto& key : keys) result.emplace(key, int(result.size()));
  return result;
}

std::vector<QuestionRatings> question_ratings(const StudyAnalysis& a,
                                              const std::vector<Rating>& ratings) {
  const bool laugh = a.item == "laugh";
  const auto item_of = [laugh](const Rating& r) { return laugh ? r.utterance : r.video; };
  const auto participants =
      indices(sorted_keys(ratings, [](const Rating& r) { return r.participant; }));
  const auto items = indices(sorted_keys(ratings, item_of));
  const auto conditions = indices(a.conditions);
  std::vector<QuestionRatings> per_question(a.questions.size());
  for (std::size_t q = 0; q < a.questions.size(); ++q) {
    QuestionRatings& out = per_question[q];
    out.conditions = int(conditions.size());
    out.participants = int(participants.size());
    out.items = int(items.size());
    for (const Rating& r : ratings) {
      if (r.question != a.questions[q].id) continue;
      out.score.push_back(r.score);
      out.condition.push_back(conditions.at(r.condition));
      out.participant.push_back(participants.at(r.participant));
      out.item.push_back(items.at(item_of(r)));
    }
  }
  return per_question;
}

}  // namespace

StudyAnalysis analyse_study(const std::vector<Rating>& ratings,
                            const std::optional<std::vector<ParticipantRecord>>& participants,
                            const std::vector<RatingQuestion>& questions,
                            const AnalysisOptions& options) {
  StudyAnalysis a;
  a.options = options;
  a.screening = screen_ratings(ratings, participants, options.screening);
  const std::vector<Rating>& kept = a.screening.kept;
  if (kept.empty()) throw Error("ratings: no test rating is left to analyse");
  a.questions = rated_questions(ratings, questions);
  a.conditions = sorted_keys(kept, [](const Rating& r) { return r.condition; });
  if (a.conditions.size() < 2) throw Error("ratings: fewer than two conditions to compare");
  const auto analysed = sorted_keys(kept, [](const Rating& r) { return r.participant; });
  a.participants = summarize_participants({analysed.begin(), analysed.end()}, participants);
  a.ratings = int(kept.size());
  a.means = condition_means(a, kept);
  a.correlations = question_correlations(a, kept);
  a.item = one_condition_per_laugh(kept) ? "laugh" : "video";
  const auto per_question = question_ratings(a, kept);
  a.tests.resize(per_question.size());
  parallel_for(per_question.size(), [&](std::size_t q) {
    a.tests[q] = test_conditions(per_question[q], options.confidence);
  });
  return a;
}

}  // namespace lasyn
