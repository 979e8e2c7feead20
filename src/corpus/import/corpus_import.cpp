#include "corpus/import/corpus_import.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/stopwatch.hpp"
#include "corpus/import/input_pairing.hpp"
#include "face/face_bvh.hpp"
#include "face/face_corpus.hpp"
#include "face/marker_set.hpp"
#include "formats/audio_file.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/htk_label.hpp"

namespace lasyn {
namespace fs = std::filesystem;
namespace {

// Labels may overrun the audio by one audio frame (5 ms), as prepare allows.
constexpr double kLabelTolerance = 0.005;  // seconds

// "corpus/" is the directory "corpus": without the trailing separator the staging directory is
// its sibling rather than a child, and the corpus gets its name.
fs::path directory_path(const fs::path& given) {
  const fs::path p = given.lexically_normal();
  return p.has_filename() ? p : p.parent_path();
}

CorpusUtterance corpus_paths(const std::string& name) {
  return {name, "bvh/" + name + ".bvh", "wav/" + name + ".wav", "lab/" + name + ".lab"};
}

// prepare's synchronisation rule (face/face_corpus.hpp): an error past kMaxAudioMotionMismatch,
// a warning past two frames.
std::string check_sync(const UtteranceReport& r, double motion_rate) {
  const double gap = std::abs(r.audio_seconds - r.motion_seconds);
  const std::string what =
      fmt::format("{:.3f} s of motion in {} but {:.3f} s of audio in {}", r.motion_seconds,
                  r.motion_file, r.audio_seconds, r.audio_file);
  if (gap > kMaxAudioMotionMismatch)
    throw Error(r.motion_file, what + ": audio and motion are not synchronous");
  return gap > 2 / motion_rate ? what : "";
}

UtteranceReport import_utterance(const PairedUtterance& u, const MotionImportOptions& options,
                                 const fs::path& staging) {
  MotionImport m = import_motion(u.motion, options);
  UtteranceReport& r = m.report;
  r.name = u.name;
  r.audio_file = u.audio.string();
  r.label_file = u.labels.string();
  const Audio audio = read_audio(u.audio);
  r.audio_rate = audio.sample_rate;
  r.audio_seconds = audio.duration();
  r.warning = check_sync(r, options.motion_rate);
  const std::vector<Label> labels = read_labels(u.labels);
  check_labels_within(labels, to_htk_units(audio.duration()), to_htk_units(kLabelTolerance),
                      r.label_file);

  const CorpusUtterance paths = corpus_paths(u.name);
  write_face_motion(staging / paths.bvh, m.motion);
  write_wav16(staging / paths.wav, audio);
  write_labels(staging / paths.lab, labels);
  return r;
}

double common_audio_rate(const std::vector<UtteranceReport>& utterances) {
  const UtteranceReport& first = utterances.front();
  for (const UtteranceReport& u : utterances) {
    if (u.audio_rate != first.audio_rate) {
      throw Error(u.audio_file, fmt::format("{:g} Hz, but {} is {:g} Hz: a corpus has one audio "
                                            "rate",
                                            u.audio_rate, first.audio_file, first.audio_rate));
    }
  }
  return first.audio_rate;
}

CorpusManifest manifest_of(const CorpusImportOptions& o, const std::vector<UtteranceReport>& u) {
  CorpusManifest manifest;
  manifest.name = directory_path(o.out).filename().string();
  manifest.subject = o.subject.empty() ? manifest.name : o.subject;
  manifest.audio_rate = common_audio_rate(u);
  manifest.motion_rate = o.motion.motion_rate;
  manifest.markers = u.front().markers;
  for (const UtteranceReport& r : u) manifest.utterances.push_back(corpus_paths(r.name));
  return manifest;
}

}  // namespace

ImportReport import_corpus(const CorpusImportOptions& options) {
  const Stopwatch clock;
  const InputPairing pairing =
      pair_inputs(options.motion_dir, options.audio_dir, options.label_dir);
  ImportReport report;
  report.unpaired = pairing.unpaired;
  report.utterances.resize(pairing.utterances.size());
  write_directory_atomically(directory_path(options.out), [&](const fs::path& staging) {
    for (const char* dir : {"bvh", "wav", "lab"}) fs::create_directories(staging / dir);
    parallel_for(pairing.utterances.size(), [&](std::size_t i) {
      report.utterances[i] = import_utterance(pairing.utterances[i], options.motion, staging);
    });
    write_corpus_manifest(staging, manifest_of(options, report.utterances));
    write_file(staging / kImportReportName, import_report_json(report).dump(2) + "\n");
  });
  report.seconds = clock.seconds();
  return report;
}

}  // namespace lasyn
