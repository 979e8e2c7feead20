#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/rng.hpp"

namespace lasyn {

// The score of one demo-corpus laugh: when each phone sounds, with which pitch and loudness, and
// what the face does when. The acoustic generator (laugh_voice) and the motion generator
// (laugh_face) both read it, which is what makes the demo corpus synchronous by construction, and
// the corpus writer derives the transcriptions and the ground truth from it.

// The laughter phone set, after the phonetic analysis of laughter by Urbain and Dutoit (ACII 2011):
// laughs are mostly series of syllables made of an /h/-like voiceless exhalation followed by a
// voiced, often central vowel; some syllables are voiceless, some nasal (closed-mouth laughs),
// and bouts usually end with a noisy inhalation.
enum class Phone { Sil, H, A, E, I, O, Ax, M, Hin };

std::string_view phone_name(Phone phone);  // "sil" "h" "a" "e" "i" "o" "ax" "m" "hin"
bool is_voiced(Phone phone);               // vowels and m
bool is_vowel(Phone phone);

// The utterance types of the AV-LASYN corpus: laughs with all three visual classes, silent
// smiles (no sound, classes N and B only), and audible laughs that never return to a neutral
// face (classes B and L only).
enum class UtteranceKind { Full, SmileOnly, NoNeutral };

std::string_view kind_name(UtteranceKind kind);  // "full" "smile-only" "no-neutral"

// Neutral, smile ("between": the face moved, the mouth closed), audible laugh (mouth open).
enum class VisualClass { N, B, L };

std::string_view class_name(VisualClass c);  // "N" "B" "L"

struct PlannedPhone {
  Phone phone = Phone::Sil;
  double start = 0, end = 0;        // seconds, on a 1 ms grid
  double f0_start = 0, f0_end = 0;  // Hz, voiced phones only; the contour is exponential between
  double level = 0;   // peak amplitude relative to the loudest possible syllable, (0, 1]
  int syllable = -1;  // index into LaughPlan::syllables; -1 for sil and hin
};

struct PlannedSyllable {
  double start = 0, end = 0;  // onset /h/ plus nucleus
  double nucleus_start = 0,
         nucleus_end = 0;  // the vowel or nasal; for a voiceless syllable, its /h/
  bool voiced = true;
  Phone nucleus = Phone::A;
  double intensity = 0;  // (0, 1]: loudness and jaw opening; decays across a bout
  int bout = 0;
};

struct PlannedBout {
  double start = 0, end = 0;  // first syllable onset to the end of the inhalation (if any)
  int first_syllable = 0, syllable_count = 0;
  bool inhalation = false;
  double inhale_start = 0, inhale_end = 0;
  double rate = 0;  // syllables per second
};

struct VisualSegment {
  VisualClass visual_class = VisualClass::N;
  double start = 0, end = 0;  // seconds, on the 10 ms motion-frame grid
};

struct LaughPlan {
  std::string name;
  UtteranceKind kind = UtteranceKind::Full;
  double duration = 0;  // seconds, a whole number of 10 ms frames; audio and motion both last this
  double smile = 0;     // peak smile intensity of this utterance, (0, 1]
  std::vector<PlannedPhone> phones;        // contiguous over [0, duration], silences included
  std::vector<PlannedSyllable> syllables;  // in time order
  std::vector<PlannedBout> bouts;          // in time order
  std::vector<VisualSegment> visual;       // contiguous over [0, duration]

  // F0 in Hz at time t, 0 where no voiced phone sounds: the ground truth of pitch.
  double f0_at(double t) const;
  // The visual class at time t.
  VisualClass class_at(double t) const;
  // Total time of phones other than silence (the "audible laughter" of the corpus statistics).
  double audible_duration() const;
};

// One laugh of the given kind, drawn from the corpus's published statistics.
LaughPlan plan_laugh(std::string name, UtteranceKind kind, Rng& rng);

// The kinds of `count` utterances in corpus order: of 251, exactly 46 smile-only and 15
// no-neutral, as in AV-LASYN; proportionally (rounded) for other sizes; shuffled by `rng`.
std::vector<UtteranceKind> plan_corpus_kinds(int count, Rng& rng);

}  // namespace lasyn
