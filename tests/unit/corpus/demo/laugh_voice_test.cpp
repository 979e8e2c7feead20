#include "corpus/demo/laugh_voice.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "tests/support/audio_probes.hpp"
#include "tests/unit/corpus/demo/laugh_voice_plans.hpp"

namespace lasyn {
namespace {

using testing::BoutScore;
using testing::steady_plan;
using testing_support::band_energy;
using testing_support::db;
using testing_support::rms;
using testing_support::seconds;

std::vector<float> synthesize(const LaughPlan& plan, double rate = 16000, std::uint64_t seed = 1) {
  Rng rng(seed);
  return synthesize_laugh_voice(plan, rate, rng);
}

LaughPlan typical_laugh() {
  return testing::laugh_voice_plan("typical", {{8, 5.0, Phone::A, 450, 250, 5, 2, 0.4},
                                               {6, 4.0, Phone::Ax, 380, 240, -1, -1, 0.3}});
}

TEST(LaughVoice, LengthIsExactAtEveryRate) {
  LaughPlan plan = typical_laugh();
  for (double duration : {plan.duration, 4.7891}) {
    plan.duration = duration;
    plan.phones.back().end = std::max(plan.phones.back().start, duration);
    for (double rate : {16000.0, 22050.0, 44100.0, 48000.0}) {
      EXPECT_EQ(synthesize(plan, rate).size(),
                static_cast<std::size_t>(std::llround(duration * rate)))
          << duration << " s at " << rate << " Hz";
    }
  }
}

TEST(LaughVoice, PeakStaysBelowOneEvenAtFullLevel) {
  LaughPlan plan = testing::laugh_voice_plan("loud", {{10, 6.0, Phone::I, 560, 300, 4, 2, 0.6}});
  for (PlannedPhone& p : plan.phones) p.level = p.phone == Phone::Sil ? 0.0 : 1.0;
  for (double rate : {16000.0, 48000.0}) {
    const std::vector<float> x = synthesize(plan, rate);
    const float peak = *std::max_element(
        x.begin(), x.end(), [](float a, float b) { return std::abs(a) < std::abs(b); });
    EXPECT_LT(std::abs(peak), 1.0f) << rate;
    EXPECT_GT(std::abs(peak), 0.5f) << "level 1 should be loud, at " << rate;
  }
}

TEST(LaughVoice, SilenceIsARoomNoiseFloorNearMinus65Dbfs) {
  for (double rate : {16000.0, 44100.0, 48000.0}) {
    const std::vector<float> x = synthesize(testing::silent_plan(3.0), rate);
    EXPECT_NEAR(db(rms(x)), -65, 1.0) << rate;
    EXPECT_LT(std::count(x.begin(), x.end(), 0.0f), static_cast<long>(x.size() / 1000))
        << "a recording is never digital zero";
  }
}

// A silent smile: every 20 ms frame stays at the floor, and so do the silences of a laugh once
// the sound before them has died away.
TEST(LaughVoice, SilencesHoldNothingAboveTheFloor) {
  const std::vector<float> smile = synthesize(testing::silent_plan(5.0));
  for (std::size_t i = 0; i + 320 <= smile.size(); i += 320) {
    ASSERT_LT(db(rms(std::span<const float>(smile).subspan(i, 320))), -61) << "frame " << i;
  }
  const LaughPlan plan = typical_laugh();
  const std::vector<float> laugh = synthesize(plan);
  for (const PlannedPhone& p : plan.phones) {
    if (p.phone != Phone::Sil || p.end - p.start < 0.3) continue;
    EXPECT_NEAR(db(rms(seconds(laugh, 16000, p.start + 0.1, p.end))), -65, 1.5) << p.start;
  }
}

TEST(LaughVoice, SameSeedSameSamplesOtherSeedOtherSamples) {
  const LaughPlan plan = typical_laugh();
  const std::vector<float> a = synthesize(plan, 16000, 7), b = synthesize(plan, 16000, 7),
                           c = synthesize(plan, 16000, 8);
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), c.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differing += a[i] != c[i];
  EXPECT_GT(differing, a.size() * 9 / 10);
  // The generator draws from the caller's Rng, so two laughs in a row differ too.
  Rng rng(7);
  EXPECT_NE(synthesize_laugh_voice(plan, 16000, rng), synthesize_laugh_voice(plan, 16000, rng));
}

// The LPC envelope of a steady, low-pitched vowel peaks within 12% of the vowel's F1 and F2 (F0
// low and gliding, from 100 to 130 Hz, so that the harmonics sample the envelope densely).
TEST(LaughVoice, SteadyVowelSpectrumPeaksAtItsFormants) {
  struct Case {
    Phone vowel;
    double f1, f2;
  };
  for (const Case& c : {Case{Phone::A, 730, 1090}, Case{Phone::E, 530, 1840},
                        Case{Phone::I, 270, 2290}, Case{Phone::O, 570, 840}}) {
    const std::vector<float> x = synthesize(steady_plan(c.vowel, 100, 130, 0.6));
    const auto a =
        testing_support::lpc(testing_support::pre_emphasized(seconds(x, 16000, 0.3, 0.7)), 18);
    const std::vector<double> peaks = testing_support::envelope_peaks(a, 16000, 150, 4000);
    EXPECT_TRUE(testing_support::has_peak_near(peaks, c.f1, 0.12))
        << phone_name(c.vowel) << " F1: " << ::testing::PrintToString(peaks);
    EXPECT_TRUE(testing_support::has_peak_near(peaks, c.f2, 0.12))
        << phone_name(c.vowel) << " F2: " << ::testing::PrintToString(peaks);
  }
}

TEST(LaughVoice, PulseRateOfASteadyVowelIsItsF0) {
  for (double f0 : {140.0, 260.0, 420.0}) {
    for (Phone vowel : {Phone::A, Phone::I, Phone::M}) {
      const std::vector<float> x = synthesize(steady_plan(vowel, f0, f0, 0.6));
      const testing_support::Periodicity p =
          testing_support::strongest_period(seconds(x, 16000, 0.3, 0.7), 16000, 80, 700);
      EXPECT_NEAR(p.f0, f0, 0.01 * f0) << phone_name(vowel);
      EXPECT_GT(p.correlation, 0.6) << phone_name(vowel) << " at " << f0 << " Hz";
    }
  }
}

// Harmonics-to-noise ratio by autocorrelation (Boersma 1993): r / (1 - r) at the period lag. It
// counts jitter and shimmer as noise too, as a listener does.
TEST(LaughVoice, VowelsAreBreathy) {
  for (Phone vowel : {Phone::A, Phone::Ax, Phone::I}) {
    const std::vector<float> x = synthesize(steady_plan(vowel, 160, 160, 0.6));
    const double r =
        testing_support::strongest_period(seconds(x, 16000, 0.3, 0.5), 16000, 80, 700).correlation;
    const double hnr = 10 * std::log10(r / (1 - r));
    EXPECT_GT(hnr, 7) << phone_name(vowel);
    EXPECT_LT(hnr, 15) << phone_name(vowel);
  }
}

// Levels are the plan's: the same phone at half the level is 6 dB softer, and vowels of the same
// level are equally loud whatever their formants and F0.
TEST(LaughVoice, LoudnessFollowsThePlannedLevel) {
  const auto vowel_rms = [](Phone vowel, double f0, double level) {
    return db(rms(seconds(synthesize(steady_plan(vowel, f0, f0, 0.4, level)), 16000, 0.2, 0.6)));
  };
  EXPECT_NEAR(vowel_rms(Phone::A, 300, 0.5) - vowel_rms(Phone::A, 300, 1), -6.02, 0.2);
  const double reference = vowel_rms(Phone::A, 300, 1);
  for (Phone vowel : {Phone::E, Phone::I, Phone::O, Phone::Ax, Phone::M}) {
    for (double f0 : {180.0, 450.0}) {
      EXPECT_NEAR(vowel_rms(vowel, f0, 1), reference, 1.5) << phone_name(vowel) << " " << f0;
    }
  }
}

// /h/ is breath through the tract of the coming vowel: before /i/ its energy lies high (F2 near
// 2300 Hz), before /a/ low (F1 and F2 near 1 kHz).
TEST(LaughVoice, OnsetHTakesTheTractOfItsVowel) {
  const auto h_balance = [](Phone vowel) {
    testing::VoicePlanBuilder b("h");
    b.silence(0.2);
    b.syllable(0.4, 0.2, vowel, 250, 1);
    b.silence(0.2);
    const std::vector<float> x = synthesize(b.finish());
    const auto h = seconds(x, 16000, 0.22, 0.37);
    return db(std::sqrt(band_energy(h, 1900, 2700, 16000) / band_energy(h, 500, 1300, 16000)));
  };
  EXPECT_GT(h_balance(Phone::I) - h_balance(Phone::A), 6);
}

TEST(LaughVoice, VoicelessSyllablesAndInhalationsAreAperiodic) {
  const LaughPlan plan = typical_laugh();
  const std::vector<float> x = synthesize(plan);
  int checked = 0;
  for (const PlannedPhone& p : plan.phones) {
    if (p.end - p.start < 0.1) continue;
    const auto middle = seconds(x, 16000, p.start + 0.03, p.end - 0.03);
    const double r = testing_support::strongest_period(middle, 16000, 80, 700).correlation;
    if (p.phone == Phone::H || p.phone == Phone::Hin) {
      EXPECT_LT(r, 0.4) << phone_name(p.phone) << " at " << p.start;
      ++checked;
    } else if (is_voiced(p.phone)) {
      EXPECT_GT(r, 0.6) << phone_name(p.phone) << " at " << p.start;
    }
  }
  EXPECT_GE(checked, 3);
}

// A hummed /m/ is a low murmur: much less of its energy above the antiformant than a vowel has.
TEST(LaughVoice, NasalIsALowMurmur) {
  const auto tilt = [](Phone phone) {
    const std::vector<float> voice = synthesize(steady_plan(phone, 200, 200, 0.5));
    const auto x = seconds(voice, 16000, 0.3, 0.6);
    return db(std::sqrt(band_energy(x, 100, 500, 16000) / band_energy(x, 800, 3000, 16000)));
  };
  EXPECT_GT(tilt(Phone::M) - tilt(Phone::A), 15);
  EXPECT_GT(tilt(Phone::M) - tilt(Phone::I), 6);
}

// Inhalations are softer than the exhalations around them.
TEST(LaughVoice, InhalationsAreSofterThanTheLaugh) {
  const LaughPlan plan = typical_laugh();
  const std::vector<float> x = synthesize(plan);
  for (const PlannedBout& bout : plan.bouts) {
    ASSERT_TRUE(bout.inhalation);
    const double exhaled = rms(seconds(x, 16000, bout.start, bout.inhale_start));
    const double inhaled = rms(seconds(x, 16000, bout.inhale_start, bout.inhale_end));
    EXPECT_LT(db(inhaled), db(exhaled) - 6);
  }
}

// The energy envelope of a bout is modulated at its syllable rate: the modulation spectrum of
// the 10 ms RMS envelope peaks there.
TEST(LaughVoice, EnergyEnvelopeBeatsAtTheSyllableRate) {
  for (double rate : {4.0, 5.5}) {
    const LaughPlan plan =
        testing::laugh_voice_plan("rate", {{12, rate, Phone::A, 400, 300, -1, -1, 0}});
    const std::vector<float> x = synthesize(plan);
    const PlannedBout& bout = plan.bouts.front();
    std::vector<float> envelope;
    for (double t = bout.start; t + 0.01 <= bout.end; t += 0.01) {
      envelope.push_back(static_cast<float>(rms(seconds(x, 16000, t, t + 0.01))));
    }
    double best = 0, best_hz = 0;
    for (double hz = 2; hz <= 10; hz += 0.05) {
      const double m = testing_support::dft_magnitude(envelope, hz, 100);
      if (m > best) best = m, best_hz = hz;
    }
    EXPECT_NEAR(best_hz, rate, 0.3);
  }
}

// Formants and filters are defined in hertz: at 48 kHz a vowel has the spectrum it has at 16 kHz
// (plus bandwidth above 8 kHz), within 1 dB in every octave band.
TEST(LaughVoice, SpectrumDoesNotDependOnTheSampleRate) {
  const LaughPlan plan = steady_plan(Phone::A, 220, 220, 0.5);
  const std::vector<float> low = synthesize(plan, 16000), high = synthesize(plan, 48000);
  for (double band = 125; band < 6000; band *= 2) {
    const double top = std::min(2 * band, 6000.0);  // the equalized band at 16 kHz
    const double at_16 = band_energy(seconds(low, 16000, 0.25, 0.55), band, top, 16000, 10);
    const double at_48 = band_energy(seconds(high, 48000, 0.25, 0.55), band, top, 48000, 10);
    EXPECT_NEAR(10 * std::log10(at_48 / at_16), 0, 1.0) << band << "-" << top << " Hz";
  }
}

TEST(LaughVoice, RejectsPlansItCannotSound) {
  const LaughPlan good = typical_laugh();
  Rng rng(1);
  EXPECT_THROW(synthesize_laugh_voice(good, 8000, rng), Error);
  EXPECT_THROW(synthesize_laugh_voice(good, NAN, rng), Error);
  const auto message = [&](LaughPlan plan) {
    try {
      synthesize_laugh_voice(plan, 16000, rng);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto voiced = std::find_if(good.phones.begin(), good.phones.end(),
                                   [](const PlannedPhone& p) { return is_voiced(p.phone); });
  const auto index = static_cast<std::size_t>(voiced - good.phones.begin());
  LaughPlan no_f0 = good;
  no_f0.phones[index].f0_start = 0;
  EXPECT_THAT(message(no_f0),
              ::testing::StartsWith("typical: phone " + std::to_string(index) + " (a): F0"));
  LaughPlan loud = good;
  loud.phones[index].level = 2;
  EXPECT_THAT(message(loud), ::testing::HasSubstr("level"));
  LaughPlan shuffled = good;
  std::swap(shuffled.phones[1], shuffled.phones[2]);
  EXPECT_THAT(message(shuffled), ::testing::HasSubstr("before the previous phone ends"));
  LaughPlan endless = good;
  endless.duration = INFINITY;
  EXPECT_THAT(message(endless), ::testing::HasSubstr("duration"));
  LaughPlan backwards = good;
  backwards.phones[index].end = backwards.phones[index].start - 0.01;
  EXPECT_THAT(message(backwards), ::testing::HasSubstr("ends before it starts"));
}

TEST(LaughVoice, EmptyPlanIsJustTheFloor) {
  LaughPlan plan;
  plan.duration = 0.5;
  const std::vector<float> x = synthesize(plan);
  ASSERT_EQ(x.size(), 8000u);
  EXPECT_NEAR(db(rms(x)), -65, 1.5);
}

}  // namespace
}  // namespace lasyn
