#include "corpus/demo/demo_corpus.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "corpus/demo/laugh_face.hpp"
#include "corpus/demo/laugh_plan.hpp"
#include "corpus/demo/laugh_voice.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"
#include "formats/audio_file.hpp"
#include "formats/htk_label.hpp"

namespace lasyn {
namespace fs = std::filesystem;

namespace {

constexpr double kTruthF0Period = 0.005;
constexpr std::array kSupportedRates{16000.0, 22050.0, 32000.0, 44100.0, 48000.0};

void validate(const DemoCorpusOptions& options) {
  if (options.utterances < 1 || options.utterances > 100000) {
    throw Error("lasyn corpus: --utterances must be between 1 and 100000");
  }
  if (std::find(kSupportedRates.begin(), kSupportedRates.end(), options.audio_rate) ==
      kSupportedRates.end()) {
    throw Error(fmt::format(
        "lasyn corpus: unsupported audio rate {} Hz (use 16000, 22050, 32000, 44100 or 48000)",
        options.audio_rate));
  }
}

template <typename Segments, typename Name>
std::vector<Label> labels_of(const Segments& segments, Name name) {
  std::vector<Label> labels;
  for (const auto& s : segments)
    labels.push_back({to_htk_units(s.start), to_htk_units(s.end), name(s), {}});
  return labels;
}

std::string f0_truth(const LaughPlan& plan) {
  const auto frames = static_cast<long>(std::lround(plan.duration / kTruthF0Period));
  std::string text;
  for (long i = 0; i < frames; ++i) text += fmt::format("{:.3f}\n", plan.f0_at(i * kTruthF0Period));
  return text;
}

// Everything about one utterance that is written to disk.
void write_utterance(const fs::path& dir, const std::string& name, const LaughPlan& plan,
                     double audio_rate, Rng voice_rng, Rng face_rng) {
  Audio audio;
  audio.sample_rate = audio_rate;
  audio.samples = synthesize_laugh_voice(plan, audio_rate, voice_rng);
  write_wav16(dir / "wav" / (name + ".wav"), audio);
  write_face_motion(dir / "bvh" / (name + ".bvh"),
                    as_exported(synthesize_laugh_face(plan, face_rng)));
  write_labels(dir / "lab" / (name + ".lab"), labels_of(plan.phones, [](const PlannedPhone& p) {
                 return std::string(phone_name(p.phone));
               }));
  write_labels(dir / "truth" / "visual" / (name + ".lab"),
               labels_of(plan.visual, [](const VisualSegment& s) {
                 return std::string(class_name(s.visual_class));
               }));
  if (!plan.syllables.empty()) {
    write_labels(dir / "truth" / "syllables" / (name + ".lab"),
                 labels_of(plan.syllables, [](const PlannedSyllable& s) {
                   return std::string(s.voiced ? "voiced" : "voiceless");
                 }));
  }
  write_file(dir / "truth" / "f0" / (name + ".f0"), f0_truth(plan));
}

nlohmann::json truth_summary(const std::vector<std::string>& names,
                             const std::vector<LaughPlan>& plans) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const LaughPlan& p = plans[i];
    list.push_back({{"name", names[i]},
                    {"kind", kind_name(p.kind)},
                    {"smile", p.smile},
                    {"bouts", p.bouts.size()},
                    {"syllables", p.syllables.size()},
                    {"duration", p.duration},
                    {"audible", p.audible_duration()}});
  }
  return {{"utterances", list}};
}

}  // namespace

std::string demo_utterance_name(int index, int count) {
  const int width = std::max(3, static_cast<int>(std::to_string(count).size()));
  return fmt::format("laugh_{:0{}d}", index + 1, width);
}

CorpusManifest write_demo_corpus(const fs::path& dir, const DemoCorpusOptions& options) {
  validate(options);
  // Every utterance draws from generators forked from the seed by its index alone, so the
  // corpus is the same whatever the thread count.
  const Rng root(options.seed);
  Rng kinds_rng = root.fork(0);
  const std::vector<UtteranceKind> kinds = plan_corpus_kinds(options.utterances, kinds_rng);
  const auto count = static_cast<std::size_t>(options.utterances);
  std::vector<std::string> names(count);
  std::vector<LaughPlan> plans(count);
  {
    Progress progress("generating demo corpus", count);
    parallel_for(
        count,
        [&](std::size_t i) {
          const Rng utterance = root.fork(1 + i);
          names[i] = demo_utterance_name(static_cast<int>(i), options.utterances);
          Rng plan_rng = utterance.fork(0);
          plans[i] = plan_laugh(names[i], kinds[i], plan_rng);
          write_utterance(dir, names[i], plans[i], options.audio_rate, utterance.fork(1),
                          utterance.fork(2));
          progress.advance();
        },
        options.threads);
  }
  write_file(dir / "truth" / "truth.json", truth_summary(names, plans).dump(2) + "\n");

  CorpusManifest manifest;
  manifest.name = "lasyn demo laughter corpus";
  manifest.subject = "synthetic male laugher";
  manifest.audio_rate = options.audio_rate;
  for (const MarkerInfo& m : marker_set()) manifest.markers.emplace_back(m.name);
  for (const std::string& name : names) {
    manifest.utterances.push_back(
        {name, "bvh/" + name + ".bvh", "wav/" + name + ".wav", "lab/" + name + ".lab"});
  }
  manifest.generator = {{"program", "lasyn corpus"},
                        {"version", LASYN_VERSION},
                        {"seed", options.seed},
                        {"utterances", options.utterances},
                        {"audio_rate", options.audio_rate}};
  write_corpus_manifest(dir, manifest);
  return manifest;
}

}  // namespace lasyn
