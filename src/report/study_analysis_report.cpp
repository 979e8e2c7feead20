#include "report/study_analysis_report.hpp"

#include <fmt/format.h>

#include "analysis/analysis_tables.hpp"
#include "analysis/figure5_chart.hpp"
#include "core/files.hpp"
#include "report/run_report_html.hpp"

namespace lasyn {

namespace {

std::string cell(const std::string& text) { return markup_escape(text); }
std::string p_value(double p) { return p < 0.0001 ? "&lt; 0.0001" : format_number(p, 4); }
std::string yes_no(bool value) { return value ? "yes" : "no"; }

std::string participants_html(const StudyAnalysis& a) {
  const ParticipantSummary& s = a.participants;
  std::string body = "<p>" + cell(participant_sentence(s)) + ", " + std::to_string(a.ratings) +
                     " analysed scores.</p>\n";
  HtmlTable answers{{"answer", "participants"}, {}, "facts"};
  for (const auto& [gender, n] : s.gender)
    answers.rows.push_back({cell(gender), std::to_string(n)});
  for (const auto& [field, n] : s.yes)
    answers.rows.push_back({cell(field + ": yes"), std::to_string(n)});
  for (const auto& [how, n] : s.listening)
    answers.rows.push_back({cell("listening: " + how), std::to_string(n)});
  if (s.with_answers < s.participants)
    body += fmt::format(
        "<p class=\"missing\">{} of the {} participants have no questionnaire "
        "answers (no participants.csv, or not in it).</p>\n",
        s.participants - s.with_answers, s.participants);
  if (!answers.rows.empty()) body += format_html_table(answers);
  const std::string rules = format_screening_rules(a.options.screening);
  body += "<h3>Screening</h3>\n<p>Rules: " + (rules.empty() ? "none" : cell(rules)) + ".</p>\n";
  HtmlTable screened{{"participant", "rule", "scope", "ratings", "detail"}, {}, "facts"};
  for (const auto& e : a.screening.entries)
    screened.rows.push_back({cell(e.participant), cell(e.rule), e.whole ? "participant" : "ratings",
                             std::to_string(e.ratings), cell(e.detail)});
  if (!screened.rows.empty()) body += format_html_table(screened);
  return body;
}

std::string means_html(const StudyAnalysis& a, const std::string& figure5) {
  std::string body = "<div class=\"figures\"><figure>" + inline_svg(figure5, "figure5-") +
                     "<figcaption>Mean score per condition and question, with its standard "
                     "error (the paper's Figure 5).</figcaption></figure></div>\n";
  const int percent = int(100 * a.options.interval_confidence + 0.5);
  HtmlTable t{{"question", "condition", "n", "mean", "SD", "SE",
               fmt::format("{} % CI (t)", percent), fmt::format("{} % CI (bounded)", percent)},
              {},
              ""};
  for (std::size_t q = 0; q < a.questions.size(); ++q)
    for (std::size_t c = 0; c < a.conditions.size(); ++c) {
      const ScoreSummary& s = a.means[q][c];
      t.rows.push_back(
          {cell(a.questions[q].id), cell(a.conditions[c]), std::to_string(s.n),
           format_number(s.mean, 3), format_number(s.sd, 3), format_number(s.se, 3),
           format_number(s.t_low, 3) + " &ndash; " + format_number(s.t_high, 3),
           format_number(s.bounded_low, 3) + " &ndash; " + format_number(s.bounded_high, 3)});
    }
  return body + format_html_table(t);
}

std::string correlations_html(const StudyAnalysis& a) {
  HtmlTable t{{"questions", "n", "r", "95 % CI (Fisher z)", "p"}, {}, ""};
  for (const auto& [qa, qb, c] : a.correlations)
    t.rows.push_back({cell(qa + " – " + qb), std::to_string(c.n), format_number(c.r, 3),
                      format_number(c.low, 3) + " &ndash; " + format_number(c.high, 3),
                      p_value(c.p)});
  return "<p>Pearson's r between the scores one participant gave one video on two questions "
         "(the paper: 0.89, 0.82, 0.80).</p>\n" +
         format_html_table(t);
}

std::string pair_cells(const PairComparison& p) {
  return format_number(p.difference, 3) + "</td><td>" + format_number(p.low, 3) + " &ndash; " +
         format_number(p.high, 3) + "</td><td>" + p_value(p.p_adjusted) + "</td><td>" +
         yes_no(p.significant);
}

std::string tests_html(const StudyAnalysis& a) {
  const int percent = int(100 * a.options.confidence + 0.5);
  std::string body = fmt::format(
      "<p>Per question: the paper's one-way ANOVA over all scores and Tukey HSD (Tukey&ndash;"
      "Kramer) at {0} %, beside the mixed model score ~ condition + (1 | participant) + (1 | "
      "{1}) fitted by REML, its contrasts Tukey-adjusted at {0} %. The ANOVA treats the 27 "
      "scores of one participant as independent; the mixed model does not, and its intervals "
      "are wider where participants or {1}s differ.</p>\n",
      percent, a.item);
  for (std::size_t q = 0; q < a.questions.size(); ++q) {
    const ConditionTests& t = a.tests[q];
    body += fmt::format("<h3>{} {}</h3>\n<p>ANOVA: F({}, {}) = {}, p {}.</p>\n",
                        cell(a.questions[q].id), cell(a.questions[q].text), t.anova.df_between,
                        t.anova.df_within, format_number(t.anova.f, 2),
                        t.anova.p < 0.0001 ? "&lt; 0.0001" : "= " + format_number(t.anova.p, 4));
    HtmlTable pairs{{"pair", "HSD difference", "interval", "p", "significant", "mixed difference",
                     "interval", "p", "significant", "agree"},
                    {},
                    ""};
    for (std::size_t i = 0; i < t.tukey.size(); ++i) {
      const PairComparison &hsd = t.tukey[i], &mixed = t.mixed_pairs[i];
      pairs.rows.push_back({cell(a.conditions[hsd.b] + " – " + a.conditions[hsd.a]),
                            pair_cells(hsd), pair_cells(mixed),
                            yes_no(hsd.significant == mixed.significant)});
    }
    body += format_html_table(pairs);
  }
  return body;
}

std::string mixed_model_html(const StudyAnalysis& a) {
  HtmlTable t{{"question", "participant variance", a.item + " variance", "residual variance",
               "REML log-likelihood", "converged"},
              {},
              ""};
  for (std::size_t c = 0; c < a.conditions.size(); ++c) t.header.push_back(a.conditions[c]);
  for (std::size_t q = 0; q < a.questions.size(); ++q) {
    const CrossedMixedModelFit& f = a.tests[q].mixed;
    std::vector<std::string> row = {cell(a.questions[q].id),
                                    format_number(f.variance1, 4),
                                    format_number(f.variance2, 4),
                                    format_number(f.residual_variance, 4),
                                    format_number(f.reml_log_likelihood, 2),
                                    yes_no(f.converged)};
    for (Eigen::Index c = 0; c < f.beta.size(); ++c)
      row.push_back(format_number(f.beta(c), 3) + " ± " +
                    format_number(std::sqrt(f.beta_covariance(c, c)), 3));
    t.rows.push_back(row);
  }
  return "<p>Variance components and condition means (± SE) of the mixed model.</p>\n" +
         format_html_table(t);
}

}  // namespace

std::string study_analysis_html(const StudyAnalysis& a, const std::string& figure5,
                                const AnalysisReportOptions& options) {
  std::string body = "<p>" + cell(options.source) + "</p>\n";
  if (options.simulated)
    body +=
        "<p class=\"missing\">Simulated raters: every participant here was made by "
        "<code>lasyn study simulate</code>. These figures show the analysis at work, not how "
        "people judge the videos.</p>\n";
  body += html_section("participants", "Participants", participants_html(a)) +
          html_section("means", "Mean scores (Figure 5)", means_html(a, figure5)) +
          html_section("correlations", "Correlations between the questions", correlations_html(a)) +
          html_section("tests", "Conditions compared", tests_html(a)) +
          html_section("mixed-model", "The mixed model", mixed_model_html(a));
  return html_page("lasyn study analysis",
                   {{"participants", "Participants"},
                    {"means", "Means"},
                    {"correlations", "Correlations"},
                    {"tests", "Conditions compared"},
                    {"mixed-model", "Mixed model"}},
                   body);
}

void write_study_analysis(const std::filesystem::path& dir, const StudyAnalysis& analysis,
                          const AnalysisReportOptions& options,
                          const std::function<void(const std::filesystem::path&)>& extra) {
  const std::string figure5 =
      figure5_svg(analysis, options.simulated ? "simulated raters" : std::string());
  write_directory_atomically(dir, [&](const std::filesystem::path& staging) {
    if (extra) extra(staging);
    for (const auto& [name, content] : analysis_tables(analysis))
      write_file(staging / name, content);
    write_file(staging / "figure5.svg", figure5);
    write_file(staging / "report.html", study_analysis_html(analysis, figure5, options));
  });
}

}  // namespace lasyn
