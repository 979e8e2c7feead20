#include "corpus/demo/laugh_plan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>

namespace lasyn {

std::string_view phone_name(Phone phone) {
  switch (phone) {
    case Phone::Sil: return "sil";
    case Phone::H: return "h";
    case Phone::A: return "a";
    case Phone::E: return "e";
    case Phone::I: return "i";
    case Phone::O: return "o";
    case Phone::Ax: return "ax";
    case Phone::M: return "m";
    case Phone::Hin: return "hin";
  }
  return "?";
}

bool is_vowel(Phone phone) {
  return phone == Phone::A || phone == Phone::E || phone == Phone::I || phone == Phone::O ||
         phone == Phone::Ax;
}

bool is_voiced(Phone phone) { return is_vowel(phone) || phone == Phone::M; }

std::string_view kind_name(UtteranceKind kind) {
  switch (kind) {
    case UtteranceKind::Full: return "full";
    case UtteranceKind::SmileOnly: return "smile-only";
    case UtteranceKind::NoNeutral: return "no-neutral";
  }
  return "?";
}

std::string_view class_name(VisualClass c) {
  switch (c) {
    case VisualClass::N: return "N";
    case VisualClass::B: return "B";
    case VisualClass::L: return "L";
  }
  return "?";
}

double LaughPlan::f0_at(double t) const {
  auto it = std::upper_bound(phones.begin(), phones.end(), t,
                             [](double time, const PlannedPhone& p) { return time < p.start; });
  if (it == phones.begin()) return 0;
  const PlannedPhone& p = *std::prev(it);
  if (t >= p.end || !is_voiced(p.phone)) return 0;
  const double x = (t - p.start) / (p.end - p.start);
  return p.f0_start * std::pow(p.f0_end / p.f0_start, x);
}

VisualClass LaughPlan::class_at(double t) const {
  for (const VisualSegment& s : visual) {
    if (t < s.end) return s.visual_class;
  }
  return visual.empty() ? VisualClass::N : visual.back().visual_class;
}

double LaughPlan::audible_duration() const {
  double total = 0;
  for (const PlannedPhone& p : phones) {
    if (p.phone != Phone::Sil) total += p.end - p.start;
  }
  return total;
}

namespace {

// Times of phones live on a 1 ms grid and visual boundaries on the 10 ms motion-frame grid,
// so that labels, audio samples (16, 44.1 and 48 kHz) and motion frames line up exactly.
double on_grid(double t, double step) { return std::round(t / step) * step; }
constexpr double kPhoneGrid = 0.001;
constexpr double kFrameGrid = 0.01;

// The figures below are chosen so that, over the default 251 utterances, the corpus matches
// AV-LASYN's published totals (48 min of visual laughter, 13 min audible, 46 silent smiles,
// 15 laughs without a neutral face) and the phonetics of laughter: 4-6 syllables per second,
// male laughter F0 of 200-500 Hz decaying across a bout, inhalations of 0.2-0.6 s.
Phone draw_bout_vowel(Rng& rng) {
  constexpr std::array<std::pair<Phone, double>, 5> kWeights{
      {{Phone::A, 0.35}, {Phone::Ax, 0.30}, {Phone::E, 0.15}, {Phone::O, 0.10}, {Phone::I, 0.10}}};
  double u = rng.uniform();
  for (const auto& [phone, weight] : kWeights) {
    if (u < weight) return phone;
    u -= weight;
  }
  return Phone::A;
}

int draw_bout_count(Rng& rng) {
  const double u = rng.uniform();
  return u < 0.5 ? 1 : (u < 0.82 ? 2 : 3);
}

class PlanBuilder {
 public:
  PlanBuilder(LaughPlan& plan, Rng& rng) : plan_(plan), rng_(rng) {}

  // Appends a visual segment; its boundaries snap to the frame grid.
  void visual(VisualClass c, double end) {
    const double start = plan_.visual.empty() ? 0.0 : plan_.visual.back().end;
    plan_.visual.push_back({c, start, on_grid(end, kFrameGrid)});
  }

  void phone(Phone phone, double end, double level = 0, double f0_start = 0, double f0_end = 0,
             int syllable = -1) {
    const double start = plan_.phones.empty() ? 0.0 : plan_.phones.back().end;
    plan_.phones.push_back(
        {phone, start, on_grid(end, kPhoneGrid), f0_start, f0_end, level, syllable});
  }

  // A bout of laughter starting at `t`; returns its end.
  double bout(double t, int index) {
    PlannedBout b;
    b.start = on_grid(t, kPhoneGrid);
    b.rate = rng_.uniform(4.0, 6.0);
    b.first_syllable = static_cast<int>(plan_.syllables.size());
    b.syllable_count =
        std::clamp(static_cast<int>(std::lround(rng_.lognormal_mean_cv(9.0, 0.45))), 2, 22);
    const double f0_first = std::clamp(rng_.normal(400, 55), 260.0, 520.0);
    const double f0_decay = rng_.uniform(0.55, 0.8);
    const double loud_first = rng_.uniform(0.75, 1.0);
    const double loud_decay = rng_.uniform(0.35, 0.7);
    const Phone vowel = draw_bout_vowel(rng_);

    phone(Phone::Sil, b.start);
    for (int k = 0; k < b.syllable_count; ++k) {
      const double x = b.syllable_count > 1 ? static_cast<double>(k) / (b.syllable_count - 1) : 0.0;
      const double f0 =
          std::max(170.0, f0_first * std::pow(f0_decay, x) * rng_.uniform(0.95, 1.05));
      const double intensity = loud_first * std::pow(loud_decay, x) * rng_.uniform(0.85, 1.0);
      // Syllables slow down towards the end of a bout and turn voiceless more often.
      const double period = rng_.uniform(0.85, 1.15) * (1.0 + 0.25 * x * x) / b.rate;
      const bool voiced = !rng_.chance(0.06 + 0.15 * x);
      t = syllable(t, period, k == 0, voiced, voiced && rng_.chance(0.06) ? Phone::M : vowel, f0,
                   intensity, index);
    }
    b.end = plan_.phones.back().end;
    if (rng_.chance(0.8)) {
      b.inhalation = true;
      b.inhale_start = on_grid(b.end + rng_.uniform(0.03, 0.15), kPhoneGrid);
      b.inhale_end = on_grid(b.inhale_start + rng_.uniform(0.2, 0.6), kPhoneGrid);
      phone(Phone::Sil, b.inhale_start);
      phone(Phone::Hin, b.inhale_end, rng_.uniform(0.15, 0.3));
      b.end = b.inhale_end;
    }
    plan_.bouts.push_back(b);
    return b.end;
  }

 private:
  double syllable(double t, double period, bool first, bool voiced, Phone nucleus, double f0,
                  double intensity, int bout) {
    PlannedSyllable s;
    s.start = on_grid(t, kPhoneGrid);
    s.voiced = voiced;
    s.nucleus = voiced ? nucleus : Phone::H;
    s.intensity = intensity;
    s.bout = bout;
    const int index = static_cast<int>(plan_.syllables.size());
    if (!voiced) {
      s.nucleus_start = s.start;
      s.end = s.nucleus_end = on_grid(t + std::max(period, 0.12), kPhoneGrid);
      phone(Phone::H, s.end, 0.4 * intensity, 0, 0, index);
    } else {
      // A bout's first /h/ is a longer exhalation; later ones take a third of the period.
      const double onset = first ? rng_.uniform(0.06, 0.1) : period * rng_.uniform(0.3, 0.45);
      s.nucleus_start = on_grid(t + onset, kPhoneGrid);
      s.end = s.nucleus_end = on_grid(t + std::max(period, onset + 0.06), kPhoneGrid);
      phone(Phone::H, s.nucleus_start, 0.35 * intensity, 0, 0, index);
      const double level = nucleus == Phone::M ? 0.5 * intensity : intensity;
      phone(nucleus, s.end, level, f0 * rng_.uniform(1.0, 1.08), f0 * rng_.uniform(0.85, 0.95),
            index);
    }
    plan_.syllables.push_back(s);
    return s.end;
  }

  LaughPlan& plan_;
  Rng& rng_;
};

// The audible part: bouts separated by pauses, visually one L segment, or L-B-L where a long
// pause lets the mouth close while the smile stays. Starts at visual time `t` (the jaw opens
// just before the first sound) and returns the visual end of the last L segment.
double plan_bouts(PlanBuilder& builder, double t, Rng& rng) {
  constexpr double kJawLead = 0.06, kJawLag = 0.12;
  const int count = draw_bout_count(rng);
  double sound = t + kJawLead;
  for (int i = 0; i < count; ++i) {
    const double end = builder.bout(sound, i);
    if (i + 1 == count) return end + kJawLag;
    const double pause = rng.uniform(0.25, 1.3);
    if (pause > 0.7) {
      builder.visual(VisualClass::L, end + 0.15);
      builder.visual(VisualClass::B, end + pause - 0.12);
    }
    sound = end + pause;
  }
  return sound;
}

}  // namespace

LaughPlan plan_laugh(std::string name, UtteranceKind kind, Rng& rng) {
  LaughPlan plan;
  plan.name = std::move(name);
  plan.kind = kind;
  PlanBuilder builder(plan, rng);

  if (kind == UtteranceKind::SmileOnly) {
    plan.smile = rng.uniform(0.4, 0.9);
    builder.visual(VisualClass::N, rng.uniform(1.0, 2.5));
    builder.visual(VisualClass::B,
                   plan.visual.back().end + std::clamp(rng.lognormal_mean_cv(7.0, 0.4), 2.0, 15.0));
    builder.visual(VisualClass::N, plan.visual.back().end + rng.uniform(1.0, 2.5));
  } else {
    plan.smile = rng.uniform(0.6, 1.0);
    // A full laugh smiles before the sound, after it, or (mostly) both, but always at least once.
    const double side = rng.uniform();
    const bool before = side < 0.85, after = side >= 0.15;
    double t = 0;
    if (kind == UtteranceKind::Full) builder.visual(VisualClass::N, t = rng.uniform(1.0, 2.6));
    if (before || kind == UtteranceKind::NoNeutral) {
      builder.visual(VisualClass::B, t += rng.uniform(0.5, 2.5));
    }
    t = plan_bouts(builder, t, rng);
    builder.visual(VisualClass::L, t);
    if (after || kind == UtteranceKind::NoNeutral) {
      builder.visual(VisualClass::B, t += std::clamp(rng.lognormal_mean_cv(2.4, 0.4), 1.0, 6.0));
    }
    if (kind == UtteranceKind::Full) builder.visual(VisualClass::N, t += rng.uniform(1.0, 2.8));
  }
  plan.duration = plan.visual.back().end;
  builder.phone(Phone::Sil, plan.duration);
  return plan;
}

std::vector<UtteranceKind> plan_corpus_kinds(int count, Rng& rng) {
  const auto share = [count](int of_251) {
    return static_cast<int>(std::lround(count * of_251 / 251.0));
  };
  std::vector<UtteranceKind> kinds(static_cast<std::size_t>(count), UtteranceKind::Full);
  const int smile_only = share(46), no_neutral = share(15);
  std::fill_n(kinds.begin(), smile_only, UtteranceKind::SmileOnly);
  std::fill_n(kinds.begin() + smile_only, no_neutral, UtteranceKind::NoNeutral);
  for (int i = count - 1; i > 0; --i) std::swap(kinds[i], kinds[rng.integer(0, i)]);
  return kinds;
}

}  // namespace lasyn
