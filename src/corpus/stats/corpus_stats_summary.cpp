// The text and JSON forms of CorpusStats: both are made from one Summary, so they always agree.
#include <fmt/format.h>

#include <numeric>

#include "corpus/stats/corpus_stats.hpp"
#include "face/visual_segments.hpp"

namespace lasyn {
namespace {

struct Summary {
  std::size_t utterances = 0, silent = 0, fewer_than_three_classes = 0, duration_mismatches = 0,
              mixed_down = 0;
  Distribution motion_seconds, audible_seconds, audible_seconds_when_sounding;
  double motion_total = 0, audible_total = 0;
  std::map<std::string, PhoneTally> phones;
  std::size_t bouts = 0, syllables = 0, voiceless = 0, audible_frames = 0, voiced_frames = 0;
  Distribution bouts_per_laugh, syllable_rate, inhalation_seconds, f0;
  std::size_t truth_frames = 0, truth_both_voiced = 0, truth_gross = 0, truth_agree = 0;
  std::array<std::size_t, 3> class_frames{};
  std::map<std::string, std::size_t> sequences;
  std::array<Distribution, 3> lip_gap;
  std::array<Distribution, 3> head_range;
};

template <typename T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

Summary summarize(const CorpusStats& stats) {
  Summary s;
  s.utterances = stats.utterances.size();
  std::vector<double> motion, audible, sounding, bouts, rates, inhalations, f0;
  std::array<std::vector<double>, 3> gaps, ranges;
  for (const UtteranceStats& u : stats.utterances) {
    motion.push_back(u.motion_seconds);
    audible.push_back(u.audible_seconds);
    if (u.audible_seconds > 0) {
      sounding.push_back(u.audible_seconds);
      bouts.push_back(static_cast<double>(u.bouts));
    } else {
      ++s.silent;
    }
    s.mixed_down += !u.audio_conversion.empty();
    // One motion frame is the finest resolution both tracks share.
    if (std::abs(u.motion_seconds - u.audio_seconds) > 1.0 / stats.manifest.motion_rate + 1e-9) {
      ++s.duration_mismatches;
    }
    for (const auto& [name, tally] : u.phones) {
      s.phones[name].count += tally.count;
      s.phones[name].seconds += tally.seconds;
    }
    s.bouts += u.bouts;
    s.syllables += u.syllables;
    s.voiceless += u.voiceless_syllables;
    append(rates, u.syllable_rates);
    append(inhalations, u.inhalation_seconds);
    append(f0, u.f0);
    s.audible_frames += u.audible_frames;
    s.voiced_frames += u.voiced_frames;
    s.truth_frames += u.truth_frames;
    s.truth_both_voiced += u.truth_both_voiced;
    s.truth_gross += u.truth_gross_errors;
    s.truth_agree += u.truth_voicing_agree;
    int classes = 0;
    for (int c = 0; c < 3; ++c) {
      s.class_frames[c] += u.class_frames[c];
      classes += u.class_frames[c] > 0;
      append(gaps[c], u.lip_gap[c]);
      ranges[c].push_back(u.head_rotation_range[c]);
    }
    if (!u.class_sequence.empty()) {
      ++s.sequences[u.class_sequence];
      if (classes < 3) ++s.fewer_than_three_classes;
    }
  }
  s.motion_total = std::accumulate(motion.begin(), motion.end(), 0.0);
  s.audible_total = std::accumulate(audible.begin(), audible.end(), 0.0);
  s.motion_seconds = lasyn::summarize(motion);
  s.audible_seconds = lasyn::summarize(audible);
  s.audible_seconds_when_sounding = lasyn::summarize(sounding);
  s.bouts_per_laugh = lasyn::summarize(bouts);
  s.syllable_rate = lasyn::summarize(rates);
  s.inhalation_seconds = lasyn::summarize(inhalations);
  s.f0 = lasyn::summarize(f0);
  for (int c = 0; c < 3; ++c) {
    s.lip_gap[c] = lasyn::summarize(gaps[c]);
    s.head_range[c] = lasyn::summarize(ranges[c]);
  }
  return s;
}

// part / whole, 0 for nothing at all.
double fraction(std::size_t part, std::size_t whole) {
  return whole ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

CorpusStatsSummary::VisualClasses visual_classes(const CorpusStats& stats, const Summary& s) {
  const double frames =
      static_cast<double>(s.class_frames[0] + s.class_frames[1] + s.class_frames[2]);
  CorpusStatsSummary::VisualClasses classes;
  classes.source = stats.visual_source;
  classes.fewer_than_three_classes = s.fewer_than_three_classes;
  for (int c = 0; c < 3; ++c) {
    classes.frame_fraction[c] = frames > 0 ? static_cast<double>(s.class_frames[c]) / frames : 0.0;
    classes.lip_gap_cm[c] = s.lip_gap[c];
  }
  classes.sequences = s.sequences;
  return classes;
}

double percent(std::size_t part, std::size_t whole) {
  return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}

std::string spread(const Distribution& d, const char* unit, int decimals = 2) {
  return fmt::format("p5 {:.{}f}  p25 {:.{}f}  median {:.{}f}  p75 {:.{}f}  p95 {:.{}f} {}", d.p5,
                     decimals, d.p25, decimals, d.median, decimals, d.p75, decimals, d.p95,
                     decimals, unit);
}

bool has_classes(const CorpusStats& stats) { return !stats.visual_source.empty(); }

void format_durations(std::string& out, const CorpusStats& stats, const Summary& s) {
  const CorpusManifest& m = stats.manifest;
  out += fmt::format("corpus      {} ({})\n", m.name, stats.directory.string());
  out += fmt::format("subject     {}\n", m.subject);
  out += fmt::format("utterances  {}   audio {:g} Hz, motion {:g} Hz, {} markers in {}\n",
                     s.utterances, m.audio_rate, m.motion_rate, m.markers.size(), m.units);
  out += fmt::format("\nvisual laughter   {:.1f} min in all, {:.2f} s per utterance ({})\n",
                     s.motion_total / 60, s.motion_seconds.mean, spread(s.motion_seconds, "s"));
  out += fmt::format(
      "audible laughter  {:.1f} min in all, {:.2f} s per utterance; {:.2f} s per utterance with "
      "sound\n",
      s.audible_total / 60, s.audible_seconds.mean, s.audible_seconds_when_sounding.mean);
  out += fmt::format("no sound at all   {} utterances\n", s.silent);
  if (s.mixed_down > 0) {
    out += fmt::format("note: {} audio files had several channels and were mixed down to mono\n",
                       s.mixed_down);
  }
  if (s.duration_mismatches > 0) {
    out += fmt::format(
        "warning: {} utterances whose audio and motion durations differ by more than a frame\n",
        s.duration_mismatches);
  }
}

void format_classes(std::string& out, const CorpusStats& stats, const Summary& s) {
  if (!has_classes(stats)) {
    out +=
        "\nvisual classes    none (no truth/visual; run lasyn prepare, or pass --visual-labels "
        "DIR)\n";
    return;
  }
  const std::size_t frames = s.class_frames[0] + s.class_frames[1] + s.class_frames[2];
  out += fmt::format("\nvisual classes    from {}\n", stats.visual_source);
  out += fmt::format("  frames          N {:.1f}%   B {:.1f}%   L {:.1f}%\n",
                     percent(s.class_frames[0], frames), percent(s.class_frames[1], frames),
                     percent(s.class_frames[2], frames));
  out += fmt::format("  fewer than 3    {} utterances ({} of them with sound)\n",
                     s.fewer_than_three_classes,
                     s.fewer_than_three_classes - std::min(s.fewer_than_three_classes, s.silent));
  std::vector<std::pair<std::size_t, std::string>> common;
  for (const auto& [sequence, n] : s.sequences) common.emplace_back(n, sequence);
  std::sort(common.begin(), common.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  out += "  sequences      ";
  for (std::size_t i = 0; i < std::min<std::size_t>(common.size(), 6); ++i) {
    out += fmt::format(" [{}] {}", common[i].second, common[i].first);
  }
  out += "\n  lip gap (cm)    upper to lower lip centre, by class\n";
  for (int c = 0; c < 3; ++c)
    out += fmt::format("    {}             {}\n", kVisualClassNames[c], spread(s.lip_gap[c], "cm"));
}

void format_phonetics(std::string& out, const Summary& s) {
  out += "\nphones            count   total s   mean ms\n";
  for (const auto& [name, tally] : s.phones) {
    out += fmt::format("  {:<14}{:>7}{:>10.1f}{:>10.0f}\n", name, tally.count, tally.seconds,
                       1000 * tally.seconds / static_cast<double>(tally.count));
  }
  out += fmt::format("bouts             {} ({:.2f} per utterance with sound)\n", s.bouts,
                     s.bouts_per_laugh.mean);
  out += fmt::format("syllables         {} ({:.1f}% voiceless)\n", s.syllables,
                     percent(s.voiceless, s.syllables));
  out += fmt::format("  rate per bout   {}\n", spread(s.syllable_rate, "syllables/s"));
  out += fmt::format("inhalations       {} ({})\n", s.inhalation_seconds.count,
                     spread(s.inhalation_seconds, "s"));
}

void format_f0(std::string& out, const CorpusStats& stats, const Summary& s) {
  out += fmt::format("\nF0 (estimated)    {} ({:.1f}% of audible frames voiced)\n",
                     spread(s.f0, "Hz", 0), percent(s.voiced_frames, s.audible_frames));
  if (stats.has_f0_truth) {
    out += fmt::format(
        "  against truth   gross errors (>20%) {:.2f}% of {} frames voiced in both; voicing agrees "
        "on {:.1f}%\n",
        percent(s.truth_gross, s.truth_both_voiced), s.truth_both_voiced,
        percent(s.truth_agree, s.truth_frames));
  }
  out += fmt::format(
      "head rotation     range per utterance, median: pitch {:.1f}  yaw {:.1f}  roll {:.1f} "
      "degrees\n",
      s.head_range[0].median, s.head_range[1].median, s.head_range[2].median);
}

}  // namespace

std::string format_corpus_stats_summary(const CorpusStats& stats) {
  const Summary s = summarize(stats);
  std::string out;
  format_durations(out, stats, s);
  format_classes(out, stats, s);
  format_phonetics(out, s);
  format_f0(out, stats, s);
  return out;
}

CorpusStatsSummary summarize_corpus_stats(const CorpusStats& stats) {
  const Summary s = summarize(stats);
  CorpusStatsSummary out;
  out.corpus = stats.manifest.name;
  out.utterances = s.utterances;
  out.audio_rate = stats.manifest.audio_rate;
  out.motion_rate = stats.manifest.motion_rate;
  out.visual_seconds = s.motion_total;
  out.visual_seconds_per_utterance = s.motion_seconds;
  out.audible_seconds = s.audible_total;
  out.audible_seconds_per_utterance = s.audible_seconds;
  out.audible_seconds_per_sounding_utterance = s.audible_seconds_when_sounding;
  out.silent_utterances = s.silent;
  out.duration_mismatches = s.duration_mismatches;
  out.audio_mixed_down = s.mixed_down;
  out.phones = s.phones;
  out.bouts = s.bouts;
  out.syllables = s.syllables;
  out.voiceless_syllables = s.voiceless;
  out.syllable_rate = s.syllable_rate;
  out.inhalation_seconds = s.inhalation_seconds;
  out.f0 = s.f0;
  out.voiced_fraction_of_audible_frames = fraction(s.voiced_frames, s.audible_frames);
  out.head_rotation_range_degrees = s.head_range;
  if (has_classes(stats)) out.visual_classes = visual_classes(stats, s);
  if (stats.has_f0_truth) {
    out.f0_against_truth = {s.truth_frames, s.truth_both_voiced,
                            fraction(s.truth_gross, s.truth_both_voiced),
                            fraction(s.truth_agree, s.truth_frames)};
  }
  return out;
}

}  // namespace lasyn
