#pragma once

#include <cstdint>
#include <vector>

#include "formats/corpus_manifest.hpp"
#include "formats/htk_label.hpp"

namespace lasyn {

// The rhythm of a laughter transcription: which labels form syllables and which syllables form
// bouts, for any phone set whose categories the corpus declares (PhoneSet). A syllable is a
// vowel or nasal nucleus with the exhalation just before it, or an exhalation standing alone
// (a voiceless syllable). A bout ends with an inhalation or at a silence of at least
// `kBoutPause`; a bout may hold no syllable (an inhalation alone).
inline constexpr double kBoutPause = 0.2;  // seconds

struct SyllableSpan {
  std::int64_t start = 0, end = 0;  // HTK units
  bool voiced = true;
};

struct BoutSpan {
  std::int64_t start = 0, end = 0;  // first to last non-silence label, inhalation included
  std::vector<SyllableSpan> syllables;
  bool inhalation = false;
  std::int64_t inhalation_time = 0;

  // Syllables per second from the first syllable onset to the last syllable end; 0 for fewer
  // than two syllables.
  double syllable_rate() const;
};

std::vector<BoutSpan> find_bouts(const std::vector<Label>& labels, const PhoneSet& phones);

}  // namespace lasyn
