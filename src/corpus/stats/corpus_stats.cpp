#include "corpus/stats/corpus_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "core/text_lines.hpp"
#include "corpus/stats/bout_structure.hpp"
#include "face/face_bvh.hpp"
#include "face/face_corpus.hpp"
#include "face/lip_opening.hpp"
#include "face/visual_segments.hpp"
#include "formats/audio_file.hpp"
#include "formats/htk_label.hpp"
#include "synth/f0_estimator.hpp"

namespace lasyn {
namespace fs = std::filesystem;

namespace {

constexpr double kF0Period = 0.005;  // the audio frame period of the whole product

double centimetres_per_unit(const std::string& units) {
  return units == "mm" ? 0.1 : (units == "m" ? 100.0 : 1.0);
}

// truth/f0/NAME.f0: one F0 value in Hz per line, 0 when unvoiced.
std::vector<double> read_f0_track(const fs::path& path) {
  const std::string text = read_file(path);
  TextLines lines(text, path.string());
  std::vector<double> values;
  while (const auto line = lines.next()) {
    std::string_view rest = *line;
    const std::string_view token = next_token(rest);
    if (token.empty()) continue;
    const std::optional<double> value = parse_finite_double(token);
    if (!value || *value < 0)
      throw lines.error("expected an F0 value in Hz, found \"" + std::string(token) + "\"");
    values.push_back(*value);
  }
  return values;
}

class UtteranceMeter {
 public:
  UtteranceMeter(const fs::path& dir, const CorpusManifest& manifest, const CorpusUtterance& u)
      : dir_(dir), manifest_(manifest), u_(u) {
    s_.name = u.name;
  }

  UtteranceStats run(const std::optional<fs::path>& visual_dir) {
    const FaceMotion motion = read_corpus_motion(dir_ / u_.bvh, manifest_);
    AudioReadResult result;
    const Audio audio = read_audio(dir_ / u_.wav, manifest_.audio_rate, &result);
    if (result.mixed_down) s_.audio_conversion = result.describe();
    s_.motion_seconds = motion.duration();
    s_.audio_seconds = audio.duration();
    const fs::path lab_path = dir_ / u_.lab;
    const std::vector<Label> labels = read_labels(lab_path);
    check_labels_within(labels, to_htk_units(audio.duration()), to_htk_units(kF0Period),
                        lab_path.string());
    count_phones(labels);
    count_bouts(labels);
    measure_f0(audio, labels);
    measure_face(motion, visual_dir);
    return std::move(s_);
  }

 private:
  void count_phones(const std::vector<Label>& labels) {
    for (const Label& label : labels) {
      PhoneTally& tally = s_.phones[label.name];
      ++tally.count;
      tally.seconds += to_seconds(label.end - label.start);
      if (manifest_.phones.category(label.name) != PhoneSet::Category::Silence) {
        s_.audible_seconds += to_seconds(label.end - label.start);
      }
    }
  }

  void count_bouts(const std::vector<Label>& labels) {
    for (const BoutSpan& bout : find_bouts(labels, manifest_.phones)) {
      ++s_.bouts;
      s_.syllables += bout.syllables.size();
      s_.voiceless_syllables += std::count_if(bout.syllables.begin(), bout.syllables.end(),
                                              [](const SyllableSpan& s) { return !s.voiced; });
      if (bout.syllable_rate() > 0) s_.syllable_rates.push_back(bout.syllable_rate());
      if (bout.inhalation) s_.inhalation_seconds.push_back(to_seconds(bout.inhalation_time));
    }
  }

  void measure_f0(const Audio& audio, const std::vector<Label>& labels) {
    const F0Estimator estimator(audio.sample_rate, F0Options{});
    const std::vector<double> f0 = estimator.Run(audio.samples);
    std::size_t label = 0;
    for (std::size_t i = 0; i < f0.size(); ++i) {
      const std::int64_t t = to_htk_units(static_cast<double>(i) * kF0Period);
      while (label < labels.size() && labels[label].end <= t) ++label;
      const bool audible =
          label < labels.size() && labels[label].start <= t &&
          manifest_.phones.category(labels[label].name) != PhoneSet::Category::Silence;
      if (!audible) continue;
      ++s_.audible_frames;
      if (f0[i] > 0) {
        ++s_.voiced_frames;
        s_.f0.push_back(f0[i]);
      }
    }
    const fs::path truth = dir_ / "truth" / "f0" / (u_.name + ".f0");
    if (fs::exists(truth)) score_f0(f0, read_f0_track(truth));
  }

  void score_f0(const std::vector<double>& estimate, const std::vector<double>& truth) {
    s_.truth_frames = std::min(estimate.size(), truth.size());
    for (std::size_t i = 0; i < s_.truth_frames; ++i) {
      const bool voiced = estimate[i] > 0, true_voiced = truth[i] > 0;
      if (voiced == true_voiced) ++s_.truth_voicing_agree;
      if (voiced && true_voiced) {
        ++s_.truth_both_voiced;
        if (std::abs(estimate[i] - truth[i]) > 0.2 * truth[i]) ++s_.truth_gross_errors;
      }
    }
  }

  void measure_face(const FaceMotion& motion, const std::optional<fs::path>& visual_dir) {
    std::vector<int> classes(motion.frames(), 0);
    if (visual_dir) classes = frame_classes(motion, *visual_dir / (u_.name + ".lab"));
    const double scale = centimetres_per_unit(manifest_.units);
    const std::vector<double> gaps = lip_opening(motion);
    for (std::size_t f = 0; f < gaps.size(); ++f) s_.lip_gap[classes[f]].push_back(gaps[f] * scale);
    for (int axis = 0; axis < 3; ++axis) {
      auto [low, high] = std::minmax_element(motion.head.begin(), motion.head.end(),
                                             [axis](const HeadPose& a, const HeadPose& b) {
                                               return a.rotation_deg[axis] < b.rotation_deg[axis];
                                             });
      if (low != motion.head.end())
        s_.head_rotation_range[axis] = high->rotation_deg[axis] - low->rotation_deg[axis];
    }
  }

  std::vector<int> frame_classes(const FaceMotion& motion, const fs::path& path) {
    const std::vector<Label> labels = read_labels(path);
    std::vector<int> classes(motion.frames(), -1);
    std::string previous;
    for (const Label& label : labels) {
      const int c = visual_class_index(label, path.string());
      if (label.name != previous)
        s_.class_sequence += (s_.class_sequence.empty() ? "" : " ") + label.name;
      previous = label.name;
      const auto first =
          static_cast<std::size_t>(std::ceil(to_seconds(label.start) * motion.frame_rate - 1e-6));
      const auto last =
          static_cast<std::size_t>(std::ceil(to_seconds(label.end) * motion.frame_rate - 1e-6));
      for (std::size_t f = first; f < std::min(last, motion.frames()); ++f) classes[f] = c;
    }
    const auto missing = std::find(classes.begin(), classes.end(), -1);
    if (missing != classes.end()) {
      throw Error(path.string(), fmt::format("no visual class for motion frame {} of {}",
                                             missing - classes.begin(), classes.size()));
    }
    for (int c : classes) ++s_.class_frames[c];
    return classes;
  }

  const fs::path& dir_;
  const CorpusManifest& manifest_;
  const CorpusUtterance& u_;
  UtteranceStats s_;
};

std::optional<fs::path> visual_label_dir(const WorkLayout& layout,
                                         const CorpusStatsOptions& options) {
  if (options.visual_labels) return options.visual_labels;
  const fs::path truth = layout.corpus_truth() / "visual";
  if (fs::is_directory(truth)) return truth;
  return std::nullopt;
}

}  // namespace

CorpusStats compute_corpus_stats(const WorkLayout& layout, const CorpusStatsOptions& options) {
  const fs::path& corpus_dir = layout.corpus;
  CorpusStats stats;
  stats.directory = corpus_dir;
  stats.manifest = read_corpus_manifest(corpus_dir);
  const std::optional<fs::path> visual = visual_label_dir(layout, options);
  if (visual) stats.visual_source = visual->string();
  stats.has_f0_truth = fs::is_directory(layout.corpus_truth() / "f0");
  const std::size_t count = stats.manifest.utterances.size();
  stats.utterances.resize(count);
  Progress progress("measuring corpus", count);
  parallel_for(
      count,
      [&](std::size_t i) {
        stats.utterances[i] =
            UtteranceMeter(corpus_dir, stats.manifest, stats.manifest.utterances[i]).run(visual);
        progress.advance();
      },
      options.threads);
  return stats;
}

}  // namespace lasyn
