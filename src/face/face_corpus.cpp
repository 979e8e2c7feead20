#include "face/face_corpus.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "face/face_bvh.hpp"
#include "formats/audio_file.hpp"

namespace lasyn {
namespace fs = std::filesystem;
namespace {

// Markers that move less than this (cm) over a whole utterance count as still: well below
// the 1e-4 cm the demo corpus stores and any optical system's noise.
constexpr double kStillRange = 1e-6;

std::optional<std::string> check_sync(const FaceMotion& motion, const fs::path& bvh,
                                      const fs::path& wav, const std::string& name) {
  const double audio = read_audio_duration(wav);
  const double gap = std::abs(audio - motion.duration());
  const std::string what = fmt::format("{:.3f} s of motion in {} but {:.3f} s of audio in {}",
                                       motion.duration(), bvh.string(), audio, wav.string());
  if (gap > kMaxAudioMotionMismatch) {
    throw Error(bvh.string(), what + ": audio and motion are not synchronous");
  }
  if (gap > 2 / motion.frame_rate) return "utterance " + name + ": " + what;
  return std::nullopt;
}

// corpus.json may leave its marker list out; then the first utterance's markers are the
// corpus's, and every other must carry the same in the same order.
void check_same_markers(const FaceMotion& motion, const MarkerLayout& layout, const fs::path& bvh) {
  if (motion.layout.names != layout.names)
    throw Error(bvh.string(), fmt::format("its {} markers are not the {} of the corpus's first "
                                          "utterance, and corpus.json lists none",
                                          motion.layout.size(), layout.size()));
}

bool face_is_still(const FaceMotion& motion) {
  const Eigen::VectorXd range =
      motion.markers.colwise().maxCoeff() - motion.markers.colwise().minCoeff();
  return range.maxCoeff() < kStillRange;
}

}  // namespace

FaceMotion read_corpus_motion(const fs::path& bvh, const CorpusManifest& manifest) {
  FaceMotion motion = read_face_motion(bvh);
  if (!manifest.markers.empty())
    motion = with_marker_order(std::move(motion), manifest.markers, bvh.string());
  if (std::abs(motion.frame_rate - manifest.motion_rate) > 1e-3 * manifest.motion_rate) {
    throw Error(bvh.string(), fmt::format("frame rate is {:g} Hz, but corpus.json says {:g} Hz",
                                          motion.frame_rate, manifest.motion_rate));
  }
  return motion;
}

std::size_t FaceCorpus::frames() const {
  return std::accumulate(
      utterances.begin(), utterances.end(), std::size_t{0},
      [](std::size_t n, const UtteranceMotion& u) { return n + u.motion.frames(); });
}

FaceCorpus read_face_corpus(const fs::path& corpus_dir, unsigned threads) {
  FaceCorpus corpus;
  corpus.directory = corpus_dir;
  corpus.manifest = read_corpus_manifest(corpus_dir);
  const std::vector<CorpusUtterance>& list = corpus.manifest.utterances;
  corpus.utterances.resize(list.size());
  std::vector<std::optional<std::string>> sync(list.size());
  std::vector<char> still(list.size());
  Progress progress("reading motion", list.size());
  parallel_for(
      list.size(),
      [&](std::size_t i) {
        const fs::path bvh = corpus_dir / list[i].bvh;
        FaceMotion motion = read_corpus_motion(bvh, corpus.manifest);
        sync[i] = check_sync(motion, bvh, corpus_dir / list[i].wav, list[i].name);
        still[i] = face_is_still(motion);
        corpus.utterances[i] = {list[i].name, std::move(motion)};
        progress.advance();
      },
      threads);
  corpus.layout =
      corpus.utterances.empty() ? template_layout() : corpus.utterances[0].motion.layout;
  for (std::size_t i = 0; i < list.size(); ++i) {
    check_same_markers(corpus.utterances[i].motion, corpus.layout, corpus_dir / list[i].bvh);
    if (sync[i]) corpus.warnings.push_back(*sync[i]);
    if (still[i]) {
      corpus.warnings.push_back("utterance " + list[i].name +
                                ": the face never moves; its transcription holds one class");
    }
  }
  if (std::all_of(still.begin(), still.end(), [](char s) { return s != 0; })) {
    throw Error((corpus_dir / kCorpusManifestName).string(),
                "no utterance has any facial motion: there is nothing to cluster");
  }
  return corpus;
}

}  // namespace lasyn
