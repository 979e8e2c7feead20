// report.html of `lasyn run`: the sections, each from the files one stage wrote, and the page
// around them. The page carries a small script that, once loaded, counts the figures that
// have a size and the thumbnails that decoded, and records script errors, in attributes of
// <html> (data-figures-shown, data-images-decoded, data-errors) next to the counts the page
// should show (data-figures, data-images): a headless browser's DOM dump then tells whether the
// page renders as intended.
#include "report/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"
#include "report/run_report_html.hpp"
#include "report/run_report_inputs.hpp"
#include "report/run_report_scores.hpp"
#include "report/run_report_stimuli.hpp"
#include "report/run_report_trajectories.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kTrajectoryExamples = 2;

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

std::string run_section(const JsonFields& t) {
  const Facts facts = {
      {"lasyn version", markup_escape(t.text_at("/lasyn_version"))},
      {"corpus", markup_escape(t.text_at("/corpus"))},
      {"utterances", format_number(t.number_at("/utterances"), 0)},
      {"renders", t.has("/render") ? markup_escape(t.text_at("/render")) : "not recorded"}};
  HtmlTable stages{{"Stage", "Seconds", ""}, {}, ""};
  double total = 0;
  const nlohmann::json& list = t.at("/stages");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = "/stages/" + std::to_string(i);
    const bool skipped = t.at(at + "/skipped").is_boolean() && t.at(at + "/skipped").get<bool>();
    const double seconds = t.number_at(at + "/seconds");
    if (std::isfinite(seconds)) total += seconds;
    stages.rows.push_back({markup_escape(t.text_at(at + "/name")), format_number(seconds, 1),
                           skipped ? "skipped (outputs up to date)" : ""});
  }
  stages.rows.push_back({"<b>total</b>", "<b>" + format_number(total, 1) + "</b>", ""});
  return html_section("run", "The run", facts_table(facts) + format_html_table(stages));
}

std::string spread(const JsonFields& s, const std::string& at, const char* unit, int decimals) {
  return fmt::format("median {} {} (p5 {}, p95 {}; {} values)",
                     format_number(s.number_at(at + "/median"), decimals), unit,
                     format_number(s.number_at(at + "/p5"), decimals),
                     format_number(s.number_at(at + "/p95"), decimals),
                     format_number(s.number_at(at + "/count"), 0));
}

std::string corpus_section(const JsonFields& s) {
  const double syllables = s.number_at("/syllables");
  Facts facts = {
      {"corpus", markup_escape(s.text_at("/corpus"))},
      {"utterances", format_number(s.number_at("/utterances"), 0) + " (" +
                         format_number(s.number_at("/silent_utterances"), 0) + " without sound)"},
      {"rates", format_number(s.number_at("/audio_rate"), 0) + " Hz audio, " +
                    format_number(s.number_at("/motion_rate"), 0) + " Hz motion"},
      {"visual laughter", format_number(s.number_at("/visual_seconds/total") / 60, 1) +
                              " min in all; per utterance " +
                              spread(s, "/visual_seconds/per_utterance", "s", 2)},
      {"audible laughter", format_number(s.number_at("/audible_seconds/total") / 60, 1) +
                               " min in all; per utterance with sound " +
                               spread(s, "/audible_seconds/per_sounding_utterance", "s", 2)},
      {"bouts, syllables",
       format_number(s.number_at("/bouts"), 0) + " bouts, " + format_number(syllables, 0) +
           " syllables (" +
           format_percent(syllables > 0 ? s.number_at("/voiceless_syllables") / syllables : NAN) +
           " voiceless)"},
      {"syllable rate per bout", spread(s, "/syllable_rate", "syllables/s", 2)},
      {"inhalations", spread(s, "/inhalation_seconds", "s", 2)},
      {"F0 (estimated)", spread(s, "/f0", "Hz", 0) + "; " +
                             format_percent(s.number_at("/voiced_fraction_of_audible_frames")) +
                             " of audible frames voiced"},
      {"head rotation range per utterance",
       "median pitch " +
           format_number(s.number_at("/head_rotation_range_degrees/pitch/median"), 1) + ", yaw " +
           format_number(s.number_at("/head_rotation_range_degrees/yaw/median"), 1) + ", roll " +
           format_number(s.number_at("/head_rotation_range_degrees/roll/median"), 1) + " degrees"}};
  if (s.has("/f0_against_truth")) {
    facts.push_back({"F0 against the truth",
                     format_percent(s.number_at("/f0_against_truth/gross_error_rate")) +
                         " gross errors (&gt;20%); voicing agrees on " +
                         format_percent(s.number_at("/f0_against_truth/voicing_agreement"))});
  }
  std::string body = facts_table(facts);

  if (s.has("/visual_classes")) {
    HtmlTable classes{{"Visual class", "Frames", "Lip gap cm (median)", "p5", "p95"}, {}, ""};
    for (const char* c : {"N", "B", "L"}) {
      const std::string gap = std::string("/visual_classes/lip_gap_cm/") + c;
      classes.rows.push_back(
          {c, format_percent(s.number_at(std::string("/visual_classes/frame_fraction/") + c)),
           format_number(s.number_at(gap + "/median"), 2),
           format_number(s.number_at(gap + "/p5"), 2),
           format_number(s.number_at(gap + "/p95"), 2)});
    }
    body += format_html_table(classes);
    body += "<p class=\"small\">" +
            format_number(s.number_at("/visual_classes/fewer_than_three_classes"), 0) +
            " utterances show fewer than three classes.</p>\n";
  } else {
    body += missing_note("No visual class statistics (corpus stats ran without visual labels).");
  }

  HtmlTable phones{{"Phone", "Count", "Seconds", "Mean ms"}, {}, ""};
  for (const auto& item : s.at("/phones").items()) {
    const std::string& phone = item.key();
    const std::string at = (nlohmann::json::json_pointer("/phones") / phone).to_string();
    const double count = s.number_at(at + "/count"), seconds = s.number_at(at + "/seconds");
    phones.rows.push_back({markup_escape(phone), format_number(count, 0), format_number(seconds, 1),
                           format_number(count > 0 ? 1000 * seconds / count : NAN, 0)});
  }
  body += format_html_table(phones);
  return html_section("corpus", "Corpus", body);
}

std::string truth_part(const JsonFields& v) {
  if (!v.has("/truth"))
    return missing_note(
        "No ground truth in this corpus (corpus/truth/visual): the clustering "
        "is not scored.");
  const Facts facts = {
      {"frames agreeing with the truth", format_percent(v.number_at("/truth/agreement"))},
      {"boundaries",
       format_number(v.number_at("/truth/found_boundaries"), 0) + " found, " +
           format_number(v.number_at("/truth/reference_boundaries"), 0) + " in the truth, " +
           format_number(v.number_at("/truth/unmatched_boundaries"), 0) + " unmatched"},
      {"boundaries within 50 ms, 100 ms",
       format_percent(v.number_at("/truth/boundaries_within_50ms")) + ", " +
           format_percent(v.number_at("/truth/boundaries_within_100ms"))},
      {"boundary offset", spread(v, "/truth/boundary_offset_seconds", "s", 3)}};
  HtmlTable confusion{{"Frames", "found N", "found B", "found L"}, {}, ""};
  const char* names[] = {"truth N", "truth B", "truth L"};
  for (int t = 0; t < 3; ++t) {
    std::vector<std::string> row = {names[t]};
    for (int f = 0; f < 3; ++f)
      row.push_back(format_number(v.number_at(fmt::format("/truth/confusion/{}/{}", t, f)), 0));
    confusion.rows.push_back(std::move(row));
  }
  return "<h3>Clustering against the ground truth</h3>\n" + facts_table(facts) +
         format_html_table(confusion);
}

std::string visual_section(const fs::path& out) {
  const fs::path dir = out / "work" / "visual";
  const nlohmann::json summary = read_required_json(dir / "summary.json");
  const JsonFields v(summary, dir / "summary.json");
  const int components = static_cast<int>(v.number_at("/pca/components"));
  const std::vector<double> rmse = v.numbers_at("/pca/rmse_cm");
  std::string body = fmt::format(
      "<p>{} frames of {} utterances. PCA keeps {} components: {} of the variance, "
      "reconstruction RMSE {} cm. GMM: {} EM iterations, mean log-likelihood {} per "
      "frame.</p>\n",
      format_number(v.number_at("/frames"), 0), format_number(v.number_at("/utterances"), 0),
      components, format_percent(v.number_at("/pca/variance_kept")),
      components >= 1 && components <= static_cast<int>(rmse.size())
          ? format_number(rmse[components - 1], 4)
          : "&ndash;",
      format_number(v.number_at("/gmm/iterations"), 0),
      format_number(v.number_at("/gmm/mean_log_likelihood"), 4));
  body += "<div class=\"figures\">\n" +
          figure(read_required_text(dir / "pca_contribution.svg"), "pca-contribution",
                 "Cumulative contribution of the principal components (the paper's Figure 3).") +
          figure(read_required_text(dir / "pca_rmse.svg"), "pca-rmse",
                 "Reconstruction RMSE against the number of components (the paper's Figure 4).") +
          "</div>\n";

  HtmlTable classes{
      {"Class", "GMM component", "Frames", "Magnitude cm", "Spread cm&sup2;"}, {}, ""};
  for (const char* c : {"N", "B", "L"}) {
    const std::string at = std::string("/classes/") + c;
    if (!v.has(at)) continue;
    classes.rows.push_back({c, format_number(v.number_at(at + "/component"), 0),
                            format_number(v.number_at(at + "/frames"), 0),
                            format_number(v.number_at(at + "/magnitude_cm"), 3),
                            format_number(v.number_at(at + "/spread_cm2"), 3)});
  }
  body += "<h3>Visual classes</h3>\n" + format_html_table(classes) + truth_part(v);
  const std::optional<std::string> clusters = read_optional_text(dir / "clusters.svg");
  body += clusters ? "<div class=\"figures\">\n" +
                         figure(*clusters, "clusters", "The frames' visual classes.") + "</div>\n"
                   : missing_note("No clusters.svg in work/visual.");
  return html_section("visual", "Visual analysis", body);
}

// One or two laughs with stimuli, held-out ones (not seen in training) first.
std::vector<std::string> trajectory_examples(const fs::path& out,
                                             const std::vector<std::string>& laughs) {
  const fs::path file = out / "work" / "visual" / "voice" / "summary.json";
  const nlohmann::json summary = read_required_json(file);
  const std::vector<std::string> held_out = JsonFields(summary, file).texts_at("/held_out");
  std::vector<std::string> chosen;
  for (const std::string& laugh : laughs)
    if (std::find(held_out.begin(), held_out.end(), laugh) != held_out.end())
      chosen.push_back(laugh);
  for (const std::string& laugh : laughs)
    if (std::find(chosen.begin(), chosen.end(), laugh) == chosen.end()) chosen.push_back(laugh);
  if (chosen.size() > kTrajectoryExamples) chosen.resize(kTrajectoryExamples);
  return chosen;
}

std::string trajectories_section(const fs::path& out, const std::vector<std::string>& laughs) {
  const std::vector<std::string> examples = trajectory_examples(out, laughs);
  if (examples.empty())
    return html_section("trajectories", "Trajectories",
                        missing_note("No eligible laugh to show trajectories of."));
  return html_section(
      "trajectories", "Trajectories: original against synthesized",
      "<p>Eligible laughs, held-out first: the capture (corpus/bvh) and the motion synthesized "
      "from its transcription (work/synth/visual).</p>\n" +
          trajectory_figures(out / "corpus" / "bvh", out / "work" / "synth" / "visual", examples,
                             "trajectory-"));
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1250px; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #bbb; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0; }
th, td { padding: 2px 8px; border-bottom: 1px solid #e4e4e4; text-align: right; vertical-align: top; }
th:first-child, td:first-child { text-align: left; }
table.facts td:last-child { text-align: left; }
table.stimuli td { text-align: center; } table.stimuli td:first-child { text-align: left; }
.figures { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }
figure { margin: 0.4em 0; } figcaption { font-size: 0.85em; color: #555; max-width: 560px; }
svg.figure { display: block; max-width: 100%; height: auto; }
img { image-rendering: pixelated; border: 1px solid #ccc; }
.small { font-size: 0.8em; color: #555; } .missing { color: #8a4b00; font-style: italic; }
nav a { margin-right: 1em; }
)";

constexpr const char* kLoadCheck = R"(
var lasynErrors = [];
window.addEventListener('error', function (e) { lasynErrors.push(String(e.message)); });
window.addEventListener('load', function () {
  var figures = 0, images = 0;
  document.querySelectorAll('svg.figure').forEach(function (s) {
    var box = s.getBoundingClientRect();
    if (box.width > 0 && box.height > 0) figures++;
  });
  document.querySelectorAll('img').forEach(function (i) {
    if (i.complete && i.naturalWidth > 0) images++;
  });
  var root = document.documentElement;
  root.setAttribute('data-figures-shown', String(figures));
  root.setAttribute('data-images-decoded', String(images));
  root.setAttribute('data-errors', lasynErrors.join(' | '));
  root.setAttribute('data-checked', 'yes');
});
)";

std::string page(const std::string& corpus, const std::string& body) {
  const std::size_t figures = count(body, "<svg class=\"figure\""), images = count(body, "<img ");
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\" data-figures=\"{}\" data-images=\"{}\">\n<head>\n"
      "<meta charset=\"utf-8\">\n<title>lasyn run: {}</title>\n<style>{}</style>\n"
      "<script>{}</script>\n</head>\n<body>\n<h1>lasyn run: {}</h1>\n"
      "<nav><a href=\"#run\">Run</a><a href=\"#corpus\">Corpus</a><a href=\"#visual\">Visual "
      "analysis</a><a href=\"#trajectories\">Trajectories</a><a href=\"#scores\">Scores</a><a "
      "href=\"#voices\">Voices</a><a href=\"#stimuli\">Stimuli</a></nav>\n{}</body>\n</html>\n",
      figures, images, markup_escape(corpus), kStyle, kLoadCheck, markup_escape(corpus), body);
}

}  // namespace

void write_run_report(const fs::path& out) {
  const nlohmann::json timings = read_required_json(out / "timings.json");
  const JsonFields t(timings, out / "timings.json");
  const nlohmann::json stats = read_required_json(out / "corpus-stats.json");
  const StimuliSection stimuli = stimuli_section(out);
  const std::string body = run_section(t) +
                           corpus_section(JsonFields(stats, out / "corpus-stats.json")) +
                           visual_section(out) + trajectories_section(out, stimuli.laughs) +
                           html_section("scores", "Objective scores", scores_html(out)) +
                           html_section("voices", "Voice training", voices_html(out)) +
                           html_section("stimuli", "Stimuli", stimuli.html);
  write_file(out / "report.html", page(t.text_at("/corpus"), body));
}

}  // namespace lasyn
