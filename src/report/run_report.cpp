// report.html of `lasyn run`: the sections, each from the files one stage wrote, and the page
// around them. The page carries a small script that, once loaded, counts the figures that
// have a size and the thumbnails that decoded, and records script errors, in attributes of
// <html> (data-figures-shown, data-images-decoded, data-errors) next to the counts the page
// should show (data-figures, data-images): a headless browser's DOM dump then tells whether the
// page renders as intended.
#include "report/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"
#include "formats/corpus_stats_file.hpp"
#include "formats/run_timings_file.hpp"
#include "formats/visual_summary_file.hpp"
#include "formats/voice_summary_file.hpp"
#include "report/run_report_html.hpp"
#include "report/run_report_inputs.hpp"
#include "report/run_report_scores.hpp"
#include "report/run_report_stimuli.hpp"
#include "report/run_report_trajectories.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kTrajectoryExamples = 2;
constexpr std::array<const char*, 3> kClassNames{"N", "B", "L"};

using Facts = std::vector<std::pair<std::string, std::string>>;

std::string facts_table(const Facts& facts) {
  HtmlTable table{{"", ""}, {}, "facts"};
  for (const auto& [what, value] : facts) table.rows.push_back({markup_escape(what), value});
  return format_html_table(table);
}

std::string figure(const std::string& svg, const std::string& id, const std::string& caption) {
  return "<figure>" + inline_svg(svg, id + "-") + "<figcaption>" + markup_escape(caption) +
         "</figcaption></figure>\n";
}

std::string run_section(const RunTimings& t) {
  const Facts facts = {{"lasyn version", markup_escape(t.lasyn_version)},
                       {"corpus", markup_escape(t.corpus)},
                       {"utterances", format_number(static_cast<double>(t.utterances), 0)},
                       {"renders", t.render.empty() ? "not recorded" : markup_escape(t.render)}};
  HtmlTable stages{{"Stage", "Seconds", ""}, {}, ""};
  double total = 0;
  for (const StageTiming& s : t.stages) {
    if (std::isfinite(s.seconds)) total += s.seconds;
    stages.rows.push_back({markup_escape(s.name), format_number(s.seconds, 1),
                           s.skipped ? "skipped (outputs up to date)" : ""});
  }
  stages.rows.push_back({"<b>total</b>", "<b>" + format_number(total, 1) + "</b>", ""});
  return html_section("run", "The run", facts_table(facts) + format_html_table(stages));
}

std::string spread(const Distribution& d, const char* unit, int decimals) {
  return fmt::format("median {} {} (p5 {}, p95 {}; {} values)", format_number(d.median, decimals),
                     unit, format_number(d.p5, decimals), format_number(d.p95, decimals),
                     format_number(static_cast<double>(d.count), 0));
}

std::string count(std::size_t n) { return format_number(static_cast<double>(n), 0); }

Facts corpus_facts(const CorpusStatsSummary& s) {
  const double syllables = static_cast<double>(s.syllables);
  const std::array<Distribution, 3>& head = s.head_rotation_range_degrees;
  Facts facts = {
      {"corpus", markup_escape(s.corpus)},
      {"utterances", count(s.utterances) + " (" + count(s.silent_utterances) + " without sound)"},
      {"rates", format_number(s.audio_rate, 0) + " Hz audio, " + format_number(s.motion_rate, 0) +
                    " Hz motion"},
      {"visual laughter", format_number(s.visual_seconds / 60, 1) + " min in all; per utterance " +
                              spread(s.visual_seconds_per_utterance, "s", 2)},
      {"audible laughter", format_number(s.audible_seconds / 60, 1) +
                               " min in all; per utterance with sound " +
                               spread(s.audible_seconds_per_sounding_utterance, "s", 2)},
      {"bouts, syllables",
       count(s.bouts) + " bouts, " + count(s.syllables) + " syllables (" +
           format_percent(syllables > 0 ? static_cast<double>(s.voiceless_syllables) / syllables
                                        : NAN) +
           " voiceless)"},
      {"syllable rate per bout", spread(s.syllable_rate, "syllables/s", 2)},
      {"inhalations", spread(s.inhalation_seconds, "s", 2)},
      {"F0 (estimated)", spread(s.f0, "Hz", 0) + "; " +
                             format_percent(s.voiced_fraction_of_audible_frames) +
                             " of audible frames voiced"},
      {"head rotation range per utterance", "median pitch " + format_number(head[0].median, 1) +
                                                ", yaw " + format_number(head[1].median, 1) +
                                                ", roll " + format_number(head[2].median, 1) +
                                                " degrees"}};
  if (const auto& truth = s.f0_against_truth) {
    facts.push_back({"F0 against the truth", format_percent(truth->gross_error_rate) +
                                                 " gross errors (&gt;20%); voicing agrees on " +
                                                 format_percent(truth->voicing_agreement)});
  }
  return facts;
}

std::string class_table(const CorpusStatsSummary::VisualClasses& v) {
  HtmlTable classes{{"Visual class", "Frames", "Lip gap cm (median)", "p5", "p95"}, {}, ""};
  for (int c = 0; c < 3; ++c) {
    const Distribution& gap = v.lip_gap_cm[c];
    classes.rows.push_back({std::string(kClassNames[c]), format_percent(v.frame_fraction[c]),
                            format_number(gap.median, 2), format_number(gap.p5, 2),
                            format_number(gap.p95, 2)});
  }
  return format_html_table(classes) + "<p class=\"small\">" + count(v.fewer_than_three_classes) +
         " utterances show fewer than three classes.</p>\n";
}

std::string corpus_section(const CorpusStatsSummary& s) {
  std::string body = facts_table(corpus_facts(s));
  body +=
      s.visual_classes
          ? class_table(*s.visual_classes)
          : missing_note("No visual class statistics (corpus stats ran without visual labels).");
  HtmlTable phones{{"Phone", "Count", "Seconds", "Mean ms"}, {}, ""};
  for (const auto& [phone, tally] : s.phones) {
    const double n = static_cast<double>(tally.count);
    phones.rows.push_back({markup_escape(phone), format_number(n, 0),
                           format_number(tally.seconds, 1),
                           format_number(n > 0 ? 1000 * tally.seconds / n : NAN, 0)});
  }
  body += format_html_table(phones);
  return html_section("corpus", "Corpus", body);
}

std::string truth_part(const VisualPrepareSummary& v) {
  if (!v.truth)
    return missing_note(
        "No ground truth in this corpus (corpus/truth/visual): the clustering "
        "is not scored.");
  const VisualTruthSummary& t = *v.truth;
  const Facts facts = {
      {"frames agreeing with the truth", format_percent(t.agreement)},
      {"boundaries", count(t.found_boundaries) + " found, " + count(t.reference_boundaries) +
                         " in the truth, " + count(t.unmatched_boundaries) + " unmatched"},
      {"boundaries within 50 ms, 100 ms",
       format_percent(t.boundaries_within_50ms) + ", " + format_percent(t.boundaries_within_100ms)},
      {"boundary offset", spread(t.boundary_offset_seconds, "s", 3)}};
  HtmlTable confusion{{"Frames", "found N", "found B", "found L"}, {}, ""};
  const char* names[] = {"truth N", "truth B", "truth L"};
  for (int r = 0; r < 3; ++r) {
    std::vector<std::string> row = {names[r]};
    for (int f = 0; f < 3; ++f) row.push_back(count(t.confusion[r][f]));
    confusion.rows.push_back(std::move(row));
  }
  return "<h3>Clustering against the ground truth</h3>\n" + facts_table(facts) +
         format_html_table(confusion);
}

std::string visual_section(const WorkLayout& layout) {
  const fs::path dir = layout.visual().dir;
  const VisualPrepareSummary v = read_visual_summary(layout.visual().summary());
  const int components = v.components;
  std::string body = fmt::format(
      "<p>{} frames of {} utterances. PCA keeps {} components: {} of the variance, "
      "reconstruction RMSE {} cm. GMM: {} EM iterations, mean log-likelihood {} per "
      "frame.</p>\n",
      count(v.frames), count(v.utterances), components, format_percent(v.variance_kept),
      components >= 1 && components <= static_cast<int>(v.rmse_cm.size())
          ? format_number(v.rmse_cm[components - 1], 4)
          : "&ndash;",
      count(v.gmm_iterations), format_number(v.gmm_mean_log_likelihood, 4));
  body += "<div class=\"figures\">\n" +
          figure(read_required_text(dir / "pca_contribution.svg"), "pca-contribution",
                 "Cumulative contribution of the principal components (the paper's Figure 3).") +
          figure(read_required_text(dir / "pca_rmse.svg"), "pca-rmse",
                 "Reconstruction RMSE against the number of components (the paper's Figure 4).") +
          "</div>\n";

  HtmlTable classes{
      {"Class", "GMM component", "Frames", "Magnitude cm", "Spread cm&sup2;"}, {}, ""};
  for (int c = 0; c < 3; ++c) {
    const VisualClassSummary& k = v.classes[c];
    classes.rows.push_back({std::string(kClassNames[c]), format_number(k.component, 0),
                            count(k.frames), format_number(k.magnitude_cm, 3),
                            format_number(k.spread_cm2, 3)});
  }
  body += "<h3>Visual classes</h3>\n" + format_html_table(classes) + truth_part(v);
  const std::optional<std::string> clusters = read_optional_text(dir / "clusters.svg");
  body += clusters ? "<div class=\"figures\">\n" +
                         figure(*clusters, "clusters", "The frames' visual classes.") + "</div>\n"
                   : missing_note("No clusters.svg in work/visual.");
  return html_section("visual", "Visual analysis", body);
}

// One or two laughs with stimuli, held-out ones (not seen in training) first.
std::vector<std::string> trajectory_examples(const WorkLayout& layout,
                                             const std::vector<std::string>& laughs) {
  const std::vector<std::string> held_out =
      read_voice_summary(layout.visual().voice().summary()).held_out;
  std::vector<std::string> chosen;
  for (const std::string& laugh : laughs)
    if (std::find(held_out.begin(), held_out.end(), laugh) != held_out.end())
      chosen.push_back(laugh);
  for (const std::string& laugh : laughs)
    if (std::find(chosen.begin(), chosen.end(), laugh) == chosen.end()) chosen.push_back(laugh);
  if (chosen.size() > kTrajectoryExamples) chosen.resize(kTrajectoryExamples);
  return chosen;
}

// The analysis of the simulated study, when the run made one: its Figure 5 and a link to its
// own report, both said to come from simulated raters.
std::string perception_section(const WorkLayout& layout) {
  const std::optional<std::string> svg =
      read_optional_text(layout.simulated_analysis() / "figure5.svg");
  if (!svg)
    return missing_note(
        "a perception test's analysis (lasyn run --simulated-participants N "
        "analyses one taken by simulated raters)");
  return "<p class=\"missing\">Simulated raters: the study in simulated-study/ was taken by "
         "<code>lasyn study simulate</code>, not by people. The figure shows the analysis at "
         "work, not how the videos are judged. The whole analysis: <a "
         "href=\"simulated-analysis/report.html\">simulated-analysis/report.html</a>.</p>\n"
         "<div class=\"figures\">\n" +
         figure(*svg, "figure5",
                "Mean score per condition and question (± SE) from simulated raters, as the "
                "paper's Figure 5.") +
         "</div>\n";
}

std::string trajectories_section(const WorkLayout& layout, const std::vector<std::string>& laughs) {
  const std::vector<std::string> examples = trajectory_examples(layout, laughs);
  if (examples.empty())
    return html_section("trajectories", "Trajectories",
                        missing_note("No eligible laugh to show trajectories of."));
  return html_section(
      "trajectories", "Trajectories: original against synthesized",
      "<p>Eligible laughs, held-out first: the capture (corpus/bvh) and the motion synthesized "
      "from its transcription (work/synth/visual).</p>\n" +
          trajectory_figures(layout, examples, "trajectory-"));
}

}  // namespace

void write_run_report(const WorkLayout& layout) {
  const RunTimings timings = read_run_timings(layout.timings());
  const CorpusStatsSummary stats = read_corpus_stats(layout.corpus_stats());
  const StimuliSection stimuli = stimuli_section(layout);
  const std::string body =
      run_section(timings) + corpus_section(stats) + visual_section(layout) +
      trajectories_section(layout, stimuli.laughs) +
      html_section("scores", "Objective scores", scores_html(layout)) +
      html_section("voices", "Voice training", voices_html(layout)) +
      html_section("stimuli", "Stimuli", stimuli.html) +
      html_section("perception", "Perception test (simulated)", perception_section(layout));
  write_file(layout.report(), html_page("lasyn run: " + timings.corpus,
                                        {{"run", "Run"},
                                         {"corpus", "Corpus"},
                                         {"visual", "Visual analysis"},
                                         {"trajectories", "Trajectories"},
                                         {"scores", "Scores"},
                                         {"voices", "Voices"},
                                         {"stimuli", "Stimuli"},
                                         {"perception", "Perception test"}},
                                        body));
}

}  // namespace lasyn
