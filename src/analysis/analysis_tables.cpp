#include "analysis/analysis_tables.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/csv_field.hpp"

namespace lasyn {

namespace {

std::string number(double value) { return fmt::format("{}", value); }

std::string participant_summary_csv(const StudyAnalysis& a) {
  const ParticipantSummary& s = a.participants;
  std::string csv = csv_line({"measure", "value"});
  const auto row = [&csv](const std::string& measure, const std::string& value) {
    csv += csv_line({measure, value});
  };
  row("participants", std::to_string(s.participants));
  row("in_participants_csv", std::to_string(s.with_answers));
  row("simulated", std::to_string(s.simulated));
  for (const auto& [gender, count] : s.gender) row("gender_" + gender, std::to_string(count));
  row("ages", std::to_string(s.ages));
  if (s.age_mean) {
    row("age_min", number(*s.age_min));
    row("age_max", number(*s.age_max));
    row("age_mean", number(*s.age_mean));
  }
  for (const auto& [field, count] : s.yes) row(field, std::to_string(count));
  for (const auto& [answer, count] : s.listening) row("listening_" + answer, std::to_string(count));
  row("sentence", participant_sentence(s));
  return csv;
}

std::string screening_csv(const StudyAnalysis& a) {
  std::string csv = csv_line({"participant", "rule", "scope", "ratings", "detail"});
  for (const auto& e : a.screening.entries)
    csv += csv_line({e.participant, e.rule, e.whole ? "participant" : "ratings",
                     std::to_string(e.ratings), e.detail});
  return csv;
}

std::string means_csv(const StudyAnalysis& a) {
  std::string csv = csv_line({"question", "condition", "n", "mean", "sd", "se", "t_low", "t_high",
                              "bounded_low", "bounded_high"});
  for (std::size_t q = 0; q < a.questions.size(); ++q)
    for (std::size_t c = 0; c < a.conditions.size(); ++c) {
      const ScoreSummary& s = a.means[q][c];
      csv += csv_line({a.questions[q].id, a.conditions[c], std::to_string(s.n), number(s.mean),
                       number(s.sd), number(s.se), number(s.t_low), number(s.t_high),
                       number(s.bounded_low), number(s.bounded_high)});
    }
  return csv;
}

std::string correlations_csv(const StudyAnalysis& a) {
  std::string csv = csv_line({"question_a", "question_b", "n", "r", "low", "high", "p"});
  for (const auto& [qa, qb, c] : a.correlations)
    csv += csv_line(
        {qa, qb, std::to_string(c.n), number(c.r), number(c.low), number(c.high), number(c.p)});
  return csv;
}

std::string anova_csv(const StudyAnalysis& a) {
  std::string csv = csv_line(
      {"question", "df_between", "df_within", "ss_between", "ss_within", "ms_within", "f", "p"});
  for (std::size_t q = 0; q < a.questions.size(); ++q) {
    const Anova& v = a.tests[q].anova;
    csv += csv_line({a.questions[q].id, std::to_string(v.df_between), std::to_string(v.df_within),
                     number(v.ss_between), number(v.ss_within), number(v.ms_within), number(v.f),
                     number(v.p)});
  }
  return csv;
}

void pair_rows(std::string& csv, const StudyAnalysis& a, const std::string& question,
               const char* analysis, const std::vector<PairComparison>& pairs) {
  for (const auto& p : pairs)
    csv += csv_line({question, analysis, a.conditions[p.a], a.conditions[p.b], number(p.difference),
                     number(p.se), number(p.low), number(p.high), number(p.p_adjusted),
                     p.significant ? "true" : "false"});
}

std::string pairs_csv(const StudyAnalysis& a) {
  std::string csv = csv_line({"question", "analysis", "condition_a", "condition_b", "difference",
                              "se", "low", "high", "p_adjusted", "significant"});
  for (std::size_t q = 0; q < a.questions.size(); ++q) {
    pair_rows(csv, a, a.questions[q].id, "tukey-hsd", a.tests[q].tukey);
    pair_rows(csv, a, a.questions[q].id, "mixed-model", a.tests[q].mixed_pairs);
  }
  return csv;
}

std::string mixed_model_csv(const StudyAnalysis& a) {
  std::string csv = csv_line({"question", "term", "estimate", "se"});
  for (std::size_t q = 0; q < a.questions.size(); ++q) {
    const CrossedMixedModelFit& fit = a.tests[q].mixed;
    const std::string& id = a.questions[q].id;
    for (std::size_t c = 0; c < a.conditions.size(); ++c)
      csv += csv_line({id, a.conditions[c], number(fit.beta(Eigen::Index(c))),
                       number(std::sqrt(fit.beta_covariance(Eigen::Index(c), Eigen::Index(c))))});
    csv += csv_line({id, "variance_participant", number(fit.variance1), ""});
    csv += csv_line({id, "variance_" + a.item, number(fit.variance2), ""});
    csv += csv_line({id, "variance_residual", number(fit.residual_variance), ""});
    csv += csv_line({id, "reml_log_likelihood", number(fit.reml_log_likelihood), ""});
    csv += csv_line({id, "converged", fit.converged ? "true" : "false", ""});
  }
  return csv;
}

}  // namespace

std::map<std::string, std::string> analysis_tables(const StudyAnalysis& a) {
  return {{"participant-summary.csv", participant_summary_csv(a)},
          {"screening.csv", screening_csv(a)},
          {"means.csv", means_csv(a)},
          {"correlations.csv", correlations_csv(a)},
          {"anova.csv", anova_csv(a)},
          {"pairs.csv", pairs_csv(a)},
          {"mixed-model.csv", mixed_model_csv(a)}};
}

}  // namespace lasyn
