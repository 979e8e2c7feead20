#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "face/face_motion.hpp"
#include "formats/corpus_manifest.hpp"

namespace lasyn {

// The facial motion of every utterance of a corpus, read and checked for `lasyn prepare`.
struct UtteranceMotion {
  std::string name;
  FaceMotion motion;  // markers in the head frame, whatever layout the BVH had
};

struct FaceCorpus {
  std::filesystem::path directory;
  CorpusManifest manifest;
  std::vector<UtteranceMotion> utterances;  // corpus.json order
  MarkerLayout layout;                      // every utterance's markers, in this order
  std::vector<std::string> warnings;        // one line each, naming the utterance
  std::size_t frames() const;
};

// One utterance's BVH, whatever its layout, checked against corpus.json's frame rate and
// marker list (its markers put in that list's order).
FaceMotion read_corpus_motion(const std::filesystem::path& bvh, const CorpusManifest& manifest);

// Audio and motion of an utterance may differ in length by up to this much before the corpus
// is rejected as not synchronous; beyond two frames they draw a warning.
inline constexpr double kMaxAudioMotionMismatch = 0.1;  // seconds

// Reads every utterance's BVH (in parallel, with progress) and checks: its markers against
// corpus.json's list (put in its order) or, without one, the first utterance's; frame rates against
// corpus.json, the motion's length against its WAV's header, and at least one utterance with facial
// motion. A face that never moves is a warning (its transcription will hold one class). Errors name
// the file.
FaceCorpus read_face_corpus(const std::filesystem::path& corpus_dir, unsigned threads = 0);

}  // namespace lasyn
