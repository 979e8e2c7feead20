#pragma once

#include <cstdint>
#include <filesystem>

#include "formats/corpus_manifest.hpp"

namespace lasyn {

// The embedded default corpus: a synchronous audio + facial-motion laughter corpus generated to
// follow the published description of AV-LASYN (one male subject, 251 laughs, 33 markers at
// 100 Hz, 48 min of visual and 13 min of audible laughter, 46 silent smiles, 15 laughs with
// fewer than three visual classes). Besides the corpus layout of corpus_manifest.hpp it writes
// the ground truth a real corpus lacks:
//   truth/visual/NAME.lab     per-frame visual class as N/B/L segments on the 10 ms frame grid
//   truth/syllables/NAME.lab  every syllable, named "voiced" or "voiceless"
//   truth/f0/NAME.f0          F0 in Hz every 5 ms (frame i at t = i * 5 ms), 0 when unvoiced
//   truth/truth.json          per utterance: kind, smile intensity, bouts, syllables
struct DemoCorpusOptions {
  int utterances = 251;
  std::uint64_t seed = 1;
  double audio_rate = 16000;  // 16000, 22050, 32000, 44100 or 48000
  unsigned threads = 0;       // 0: one per core; the output does not depend on it
};

// Writes the corpus into `dir` (created if needed) and returns its manifest; corpus.json is
// written last, so a directory without it is an unfinished corpus. The same options give the
// same bytes.
CorpusManifest write_demo_corpus(const std::filesystem::path& dir,
                                 const DemoCorpusOptions& options);

// File name of utterance `index` (0-based) in a corpus of `count`: laugh_001, laugh_002, ...
std::string demo_utterance_name(int index, int count);

}  // namespace lasyn
