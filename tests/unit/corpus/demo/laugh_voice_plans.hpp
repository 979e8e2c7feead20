#pragma once

// Hand-built laugh plans for the tests of the acoustic generator: bouts of regular syllables
// with known phones, pitch and levels, so that the tests know what every stretch must sound
// like. Times lie on plan_laugh's 1 ms grid, durations on the 10 ms frame grid.

#include <cmath>
#include <vector>

#include "corpus/demo/laugh_plan.hpp"

namespace lasyn::testing {

struct BoutScore {
  int syllables = 8;
  double rate = 5;  // syllables per second
  Phone vowel = Phone::A;
  double f0_first = 450, f0_last = 250;  // Hz; syllable F0 decays exponentially between them
  int voiceless = -1;                    // index of a voiceless syllable; -1 for none
  int nasal = -1;                        // index of a syllable whose nucleus is m; -1 for none
  double inhalation = 0.4;               // seconds; 0 for none
  double loudness = 1;                   // intensity of the first syllable; the last has half
};

inline double on_ms_grid(double t) { return std::round(t * 1000.0) / 1000.0; }

class VoicePlanBuilder {
 public:
  explicit VoicePlanBuilder(std::string name) { plan_.name = std::move(name); }

  void silence(double seconds) { phone(Phone::Sil, seconds); }

  void bout(const BoutScore& score) {
    PlannedBout b;
    b.start = now();
    b.rate = score.rate;
    b.first_syllable = static_cast<int>(plan_.syllables.size());
    b.syllable_count = score.syllables;
    const double period = 1.0 / score.rate;
    for (int k = 0; k < score.syllables; ++k) {
      const double x = score.syllables > 1 ? k / (score.syllables - 1.0) : 0.0;
      const double f0 = score.f0_first * std::pow(score.f0_last / score.f0_first, x);
      const double intensity = score.loudness * std::pow(0.5, x);
      const Phone nucleus = k == score.voiceless ? Phone::H
                            : k == score.nasal   ? Phone::M
                                                 : score.vowel;
      syllable(period, k == 0 ? 0.08 : 0.35 * period, nucleus, f0, intensity);
    }
    b.end = now();
    if (score.inhalation > 0) {
      silence(0.08);
      b.inhalation = true;
      b.inhale_start = now();
      phone(Phone::Hin, score.inhalation, 0.25);
      b.inhale_end = b.end = now();
    }
    plan_.bouts.push_back(b);
  }

  // One syllable: an onset /h/ of `onset` seconds, then `nucleus` (H: a voiceless syllable).
  void syllable(double period, double onset, Phone nucleus, double f0, double intensity) {
    PlannedSyllable s;
    s.start = now();
    s.voiced = nucleus != Phone::H;
    s.nucleus = nucleus;
    s.intensity = intensity;
    s.bout = static_cast<int>(plan_.bouts.size());
    const int index = static_cast<int>(plan_.syllables.size());
    if (!s.voiced) {
      s.nucleus_start = s.start;
      phone(Phone::H, period, 0.4 * intensity, 0, 0, index);
    } else {
      phone(Phone::H, onset, 0.35 * intensity, 0, 0, index);
      s.nucleus_start = now();
      const double level = nucleus == Phone::M ? 0.5 * intensity : intensity;
      phone(nucleus, period - onset, level, f0 * 1.04, f0 * 0.92, index);
    }
    s.end = s.nucleus_end = now();
    plan_.syllables.push_back(s);
  }

  void phone(Phone phone, double seconds, double level = 0, double f0_start = 0, double f0_end = 0,
             int syllable = -1) {
    const double start = now();
    plan_.phones.push_back(
        {phone, start, on_ms_grid(start + seconds), f0_start, f0_end, level, syllable});
  }

  // Pads with silence to a whole number of 10 ms frames.
  LaughPlan finish(UtteranceKind kind = UtteranceKind::Full) {
    plan_.kind = kind;
    plan_.duration = std::ceil(now() * 100.0 - 1e-6) / 100.0;
    if (plan_.duration > now()) silence(plan_.duration - now());
    plan_.phones.back().end = plan_.duration;
    plan_.visual = {{VisualClass::N, 0.0, plan_.duration}};
    return plan_;
  }

 private:
  double now() const { return plan_.phones.empty() ? 0.0 : plan_.phones.back().end; }

  LaughPlan plan_;
};

// Silence, the bouts with pauses between them, silence.
inline LaughPlan laugh_voice_plan(const std::string& name, const std::vector<BoutScore>& bouts,
                                  double pause = 0.7) {
  VoicePlanBuilder builder(name);
  builder.silence(0.5);
  for (std::size_t i = 0; i < bouts.size(); ++i) {
    if (i > 0) builder.silence(pause);
    builder.bout(bouts[i]);
  }
  builder.silence(0.5);
  return builder.finish();
}

// One long nucleus between two silences, its F0 gliding exponentially from f0_start to f0_end.
inline LaughPlan steady_plan(Phone nucleus, double f0_start, double f0_end, double seconds,
                             double level = 1) {
  VoicePlanBuilder builder("steady");
  builder.silence(0.2);
  builder.phone(nucleus, seconds, level, f0_start, f0_end, -1);
  builder.silence(0.2);
  return builder.finish();
}

inline LaughPlan silent_plan(double seconds) {
  VoicePlanBuilder builder("silent");
  builder.silence(seconds);
  return builder.finish(UtteranceKind::SmileOnly);
}

}  // namespace lasyn::testing
