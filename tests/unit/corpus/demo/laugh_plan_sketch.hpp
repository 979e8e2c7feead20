#pragma once

// Hand-built laugh plans for the tests of the facial-motion generator: regular syllables at a
// fixed rate, so that the tests know exactly where every nucleus and boundary lies.

#include <cmath>
#include <vector>

#include "corpus/demo/laugh_plan.hpp"

namespace lasyn::testing {

struct PlanSketch {
  double neutral_before = 1.5;            // seconds of N before the laugh; 0 for none
  double smile_before = 0.6;              // seconds of B before the first L; 0 for none
  std::vector<int> bout_syllables = {8};  // none: a silent smile
  double rate = 5.0;                      // syllables per second
  double pause = 1.0;                     // between bouts; over 0.7 s the mouth closes (B)
  bool inhalation = true;
  double smile_after = 1.5;
  double neutral_after = 1.5;
  double smile = 0.9;
  int voiceless_every = 5;  // every n-th syllable of a bout is voiceless (0: none)
};

inline double on_frame_grid(double t) { return std::round(t * 100.0) / 100.0; }

inline void add_segment(LaughPlan& plan, VisualClass c, double end) {
  const double start = plan.visual.empty() ? 0.0 : plan.visual.back().end;
  if (on_frame_grid(end) > start) plan.visual.push_back({c, start, on_frame_grid(end)});
}

// Appends a bout starting at `t`, with intensities decaying from 1 to 0.5; returns its end.
inline double add_bout(LaughPlan& plan, const PlanSketch& sketch, int syllables, double t) {
  PlannedBout bout;
  bout.start = t;
  bout.rate = sketch.rate;
  bout.first_syllable = static_cast<int>(plan.syllables.size());
  bout.syllable_count = syllables;
  const double period = 1.0 / sketch.rate;
  for (int k = 0; k < syllables; ++k) {
    PlannedSyllable s;
    s.start = t;
    s.end = t + period;
    s.bout = static_cast<int>(plan.bouts.size());
    s.intensity = std::pow(0.5, syllables > 1 ? k / (syllables - 1.0) : 0.0);
    s.voiced = sketch.voiceless_every == 0 || (k + 1) % sketch.voiceless_every != 0;
    s.nucleus = s.voiced ? Phone::A : Phone::H;
    s.nucleus_start = s.voiced ? t + (k == 0 ? 0.08 : 0.35 * period) : t;
    s.nucleus_end = s.end;
    plan.syllables.push_back(s);
    t = s.end;
  }
  bout.end = t;
  if (sketch.inhalation) {
    bout.inhalation = true;
    bout.inhale_start = t + 0.05;
    bout.inhale_end = t + 0.35;
    bout.end = bout.inhale_end;
  }
  plan.bouts.push_back(bout);
  return bout.end;
}

// N, B, then the bouts as L (with B between bouts after a long pause), B, N, with the jaw
// opening 60 ms before the first sound and closing 120 ms after the last, as in plan_laugh.
inline LaughPlan sketch_plan(const PlanSketch& sketch) {
  LaughPlan plan;
  plan.name = "sketch";
  plan.smile = sketch.smile;
  plan.kind = sketch.bout_syllables.empty()                             ? UtteranceKind::SmileOnly
              : sketch.neutral_before == 0 && sketch.neutral_after == 0 ? UtteranceKind::NoNeutral
                                                                        : UtteranceKind::Full;
  double t = sketch.neutral_before;
  add_segment(plan, VisualClass::N, t);
  t += sketch.smile_before;
  add_segment(plan, VisualClass::B, t);
  for (std::size_t b = 0; b < sketch.bout_syllables.size(); ++b) {
    const double end = add_bout(plan, sketch, sketch.bout_syllables[b], t + 0.06);
    const bool last = b + 1 == sketch.bout_syllables.size();
    if (last) {
      t = end + 0.12;
    } else if (sketch.pause > 0.7) {
      add_segment(plan, VisualClass::L, end + 0.15);
      add_segment(plan, VisualClass::B, end + sketch.pause - 0.06);
      t = end + sketch.pause - 0.06;
    } else {
      t = end + sketch.pause - 0.06;
    }
  }
  if (!sketch.bout_syllables.empty()) add_segment(plan, VisualClass::L, t);
  t += sketch.smile_after;
  add_segment(plan, VisualClass::B, t);
  t += sketch.neutral_after;
  add_segment(plan, VisualClass::N, t);
  plan.duration = plan.visual.back().end;
  return plan;
}

}  // namespace lasyn::testing
