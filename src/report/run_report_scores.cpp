#include "report/run_report_scores.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <map>
#include <vector>

#include "core/csv_table.hpp"
#include "formats/voice_summary_file.hpp"
#include "report/run_report_html.hpp"
#include "report/run_report_inputs.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

// Sets in the order a reader wants them: what the voice learnt from, then what it did not see.
int set_rank(const std::string& set) {
  if (set == "train") return 0;
  if (set == "held-out") return 1;
  if (set == "untrainable") return 2;
  return 3;
}

std::vector<std::string> sets_of(const CsvTable& csv) {
  std::vector<std::string> sets;
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    const std::string& set = csv.text(r, "set");
    if (std::find(sets.begin(), sets.end(), set) == sets.end()) sets.push_back(set);
  }
  std::stable_sort(sets.begin(), sets.end(), [](const std::string& a, const std::string& b) {
    return set_rank(a) != set_rank(b) ? set_rank(a) < set_rank(b) : a < b;
  });
  return sets;
}

// An RMSE over all the frames of a set, from the utterances' RMSEs and frame counts.
double pooled_rmse(const CsvTable& csv, const std::string& set, const std::string& column) {
  double squares = 0, frames = 0;
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    if (csv.text(r, "set") != set) continue;
    const double value = csv.number(r, column), n = csv.number(r, "frames");
    if (!std::isfinite(value)) continue;
    squares += n * value * value, frames += n;
  }
  return frames > 0 ? std::sqrt(squares / frames) : NAN;
}

// The mean over the utterances of a set where the score exists.
double mean_over_utterances(const CsvTable& csv, const std::string& set,
                            const std::string& column) {
  double sum = 0;
  int count = 0;
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    const double value = csv.number(r, column);
    if (csv.text(r, "set") == set && std::isfinite(value)) sum += value, ++count;
  }
  return count ? sum / count : NAN;
}

std::pair<int, double> set_size(const CsvTable& csv, const std::string& set) {
  int utterances = 0;
  double frames = 0;
  for (std::size_t r = 0; r < csv.rows(); ++r)
    if (csv.text(r, "set") == set) ++utterances, frames += csv.number(r, "frames");
  return {utterances, frames};
}

std::string per_utterance(const CsvTable& csv, const std::vector<std::string>& columns,
                          const std::vector<int>& decimals) {
  HtmlTable table{{"Utterance", "Set", "Frames"}, {}, ""};
  for (const std::string& c : columns) table.header.push_back(markup_escape(c));
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    std::vector<std::string> row = {markup_escape(csv.text(r, "utterance")),
                                    markup_escape(csv.text(r, "set")),
                                    format_number(csv.number(r, "frames"), 0)};
    for (std::size_t c = 0; c < columns.size(); ++c)
      row.push_back(format_number(csv.number(r, columns[c]), decimals[c]));
    table.rows.push_back(std::move(row));
  }
  return "<details><summary>Per utterance</summary>\n" + format_html_table(table) + "</details>\n";
}

std::string visual_scores(const fs::path& file) {
  const CsvTable csv(read_required_text(file), file.string());
  HtmlTable table{{"Set", "Utterances", "Frames", "Markers RMSE cm: synthesized", "neutral face",
                   "class mean", "Head rotation RMSE deg: synthesized", "neutral face"},
                  {},
                  ""};
  for (const std::string& set : sets_of(csv)) {
    const auto [utterances, frames] = set_size(csv, set);
    table.rows.push_back({markup_escape(set), fmt::format("{}", utterances),
                          format_number(frames, 0),
                          format_number(pooled_rmse(csv, set, "synth_marker_rmse_cm"), 4),
                          format_number(pooled_rmse(csv, set, "neutral_marker_rmse_cm"), 4),
                          format_number(pooled_rmse(csv, set, "class_mean_marker_rmse_cm"), 4),
                          format_number(pooled_rmse(csv, set, "synth_rotation_rmse_deg"), 3),
                          format_number(pooled_rmse(csv, set, "neutral_rotation_rmse_deg"), 3)});
  }
  return "<h3>Visual: synthesized motion against the original capture</h3>\n" +
         format_html_table(table) +
         "<p class=\"small\">RMSEs pooled over the frames of each set (from scores.csv). "
         "Baselines: the neutral face throughout, and each frame's visual class mean.</p>\n" +
         per_utterance(csv,
                       {"synth_marker_rmse_cm", "neutral_marker_rmse_cm",
                        "class_mean_marker_rmse_cm", "synth_rotation_rmse_deg"},
                       {4, 4, 4, 3});
}

std::string audio_scores(const fs::path& file) {
  const CsvTable csv(read_required_text(file), file.string());
  HtmlTable table{
      {"Set", "Utterances", "MCD dB: synthesized", "baseline", "F0 RMSE cents: synthesized",
       "baseline", "Voicing error: synthesized", "baseline"},
      {},
      ""};
  for (const std::string& set : sets_of(csv)) {
    const auto mean = [&](const char* column) { return mean_over_utterances(csv, set, column); };
    table.rows.push_back(
        {markup_escape(set), fmt::format("{}", set_size(csv, set).first),
         format_number(mean("mcd_db"), 2), format_number(mean("baseline_mcd_db"), 2),
         format_number(mean("f0_rmse_cents"), 1), format_number(mean("baseline_f0_rmse_cents"), 1),
         format_percent(mean("voicing_error")), format_percent(mean("baseline_voicing_error"))});
  }
  return "<h3>Audio: synthesized laughter against the original recording</h3>\n" +
         format_html_table(table) +
         "<p class=\"small\">Means over the utterances of each set that have scores (laughter "
         "frames only; silent laughs have none). MCD without c0. Baseline: each phone's mean "
         "parameters.</p>\n" +
         per_utterance(csv,
                       {"mcd_db", "baseline_mcd_db", "f0_rmse_cents", "baseline_f0_rmse_cents",
                        "voicing_error", "baseline_voicing_error"},
                       {2, 2, 1, 1, 3, 3});
}

std::string names(const std::vector<std::string>& list) {
  if (list.empty()) return "none";
  std::string out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (i == 8) return fmt::format("{}, &hellip; ({})", out, list.size());
    out += (i ? ", " : "") + markup_escape(list[i]);
  }
  return out;
}

std::string voice(const WorkLayout& layout, const std::string& modality) {
  const VoiceFiles files = layout.modality(modality).voice();
  const VoiceTrainingSummary s = read_voice_summary(files.summary());
  HtmlTable table{{"", ""}, {}, "facts"};
  const auto add = [&](const std::string& what, const std::string& value) {
    table.rows.push_back({markup_escape(what), value});
  };
  add("training utterances", fmt::format("{} ({} frames)", s.training.size(),
                                         format_number(static_cast<double>(s.training_frames), 0)));
  add("held out", names(s.held_out));
  add("untrainable", names(s.untrainable));
  add("failed", names(s.failed));
  add("units, full contexts, questions",
      fmt::format("{}, {}, {}", s.units.size(), format_number(s.full_contexts, 0),
                  format_number(s.questions, 0)));
  for (const VoiceStageSummary& stage : s.stages) {
    const std::vector<double>& curve = stage.log_likelihood;
    add("log-likelihood per frame, " + stage.name,
        curve.empty()
            ? "&ndash;"
            : fmt::format("{} &rarr; {} in {} iterations", format_number(curve.front(), 3),
                          format_number(curve.back(), 3), curve.size()));
  }
  std::string html = "<h3>" + markup_escape(modality) + " voice</h3>\n<div class=\"figures\">\n" +
                     format_html_table(table);
  const std::optional<std::string> svg = read_optional_text(files.likelihood_plot());
  html += svg ? "<figure>" + inline_svg(*svg, "voice-" + modality + "-") +
                    "<figcaption>Training log-likelihood per frame.</figcaption></figure>\n"
              : missing_note("No log_likelihood.svg in work/" + modality + "/voice.");
  return html + "</div>\n";
}

}  // namespace

std::string scores_html(const WorkLayout& layout) {
  return visual_scores(layout.synth_visual / "scores.csv") +
         audio_scores(layout.synth_audio / "scores.csv");
}

std::string voices_html(const WorkLayout& layout) {
  return voice(layout, "visual") + voice(layout, "audio");
}

}  // namespace lasyn
