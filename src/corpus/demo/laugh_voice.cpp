#include "corpus/demo/laugh_voice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "corpus/demo/glottal_source.hpp"
#include "corpus/demo/inhalation.hpp"
#include "corpus/demo/phone_envelope.hpp"
#include "corpus/demo/room_noise.hpp"
#include "corpus/demo/vocal_tract.hpp"

namespace lasyn {
namespace {

constexpr double kMinRate = 16000, kMaxRate = 192000;
constexpr double kMaxDuration = 3600;
constexpr double kMinF0 = 20, kMaxF0 = 2000;
// Formants are retuned this often.
constexpr double kBlockSeconds = 0.001;
// After this long without input the tract's ringing has died away (its narrowest bandwidth,
// 100 Hz, decays by 14 dB every 5 ms).
constexpr double kRingSeconds = 0.1;
// Noise levels are set at 16 kHz and keep their power per hertz at other rates.
constexpr double kReferenceRate = 16000;
// A phone of level 1 has this RMS at the peak of its envelope; pulses and noise have crest
// factors of about 2-3 and 4, so both peak around -6 dBFS, leaving headroom. Levels are made
// independent of the tract and of F0, which the plan has already accounted for.
constexpr double kVoiceRms = 0.22;
constexpr double kBreathRms = 0.16;
// Harmonics-to-noise ratio of the voiced nuclei, before jitter and shimmer lower it further:
// breathy, as laughter vowels are. A hummed /m/ is less so: its air leaves through the nose,
// and aspiration gathered in the low murmur resonance would sound (and track) like a second,
// lower pitch when a laugh's F0 lies above that resonance.
constexpr double kVowelHnrDb = 12, kNasalHnrDb = 24;
// Loudness is computed over the band that every supported rate covers.
constexpr double kLoudnessBand = 8000;
// Peaks beyond the knee are compressed smoothly towards kCeiling instead of clipping.
constexpr double kKnee = 0.79, kCeiling = 0.99;

enum class Source { None, Voice, Breath, Inhale };

// How one planned phone is sounded.
struct PhoneSound {
  Source source = Source::None;
  double (*envelope)(double, double) = nullptr;
  bool tail = false;  // an /h/ whose breath runs on into its vowel
  TractShape tract;
  bool has_tract = false;
  double start = 0, duration = 0;  // seconds
  std::size_t begin = 0, end = 0;  // samples
  double level = 0;
  double loudness = 0;    // the source gain that gives level 1 its RMS
  double aspiration = 0;  // for a voiced phone, the gain of its aspiration relative to it
};

std::string plan_label(const LaughPlan& plan) {
  return plan.name.empty() ? std::string("laugh plan") : plan.name;
}

std::string phone_label(const LaughPlan& plan, std::size_t i) {
  return fmt::format("phone {} ({})", i, phone_name(plan.phones[i].phone));
}

// The gain that gives voiced pulses at `f0` unit RMS through `shape`: the harmonics' power.
double voice_loudness(const TractShape& shape, double f0) {
  const GlottalOptions source;
  double power = 0;
  for (int k = 1; k * f0 < kLoudnessBand; ++k) {
    const double amplitude = pulse_harmonic(source, k, f0) * tract_gain(shape, k * f0);
    power += amplitude * amplitude / 2;
  }
  return 1 / std::sqrt(power);
}

// The gain that gives white noise of unit RMS at 16 kHz (and the same power per hertz at other
// rates) unit RMS through `shape`: its power is the tract's mean squared gain over the band.
double noise_loudness(const TractShape& shape) {
  constexpr double kStep = 10;  // Hz, finer than the narrowest formant bandwidth
  double sum = 0;
  int count = 0;
  for (double f = kStep / 2; f < kLoudnessBand; f += kStep, ++count) {
    sum += std::pow(tract_gain(shape, f), 2);
  }
  return 1 / std::sqrt(sum / count);
}

bool finite_in(double x, double low, double high) {
  return std::isfinite(x) && x >= low && x <= high;
}

void validate(const LaughPlan& plan, double sample_rate) {
  const std::string label = plan_label(plan);
  if (!finite_in(sample_rate, kMinRate, kMaxRate)) {
    throw Error(label, fmt::format("sample rate {:f} Hz is outside 16000-192000 Hz", sample_rate));
  }
  if (!finite_in(plan.duration, 0, kMaxDuration)) {
    throw Error(label, fmt::format("duration {:f} s is outside 0-3600 s", plan.duration));
  }
  double previous_end = 0;
  for (std::size_t i = 0; i < plan.phones.size(); ++i) {
    const PlannedPhone& p = plan.phones[i];
    const auto fail = [&](const std::string& what) {
      throw Error(label, phone_label(plan, i) + ": " + what);
    };
    if (!std::isfinite(p.start) || !std::isfinite(p.end)) fail("times are not finite");
    if (p.end < p.start) fail("ends before it starts");
    if (p.start < previous_end - 1e-9) fail("starts before the previous phone ends");
    if (!finite_in(p.level, 0, 1)) fail(fmt::format("level {:f} is outside 0-1", p.level));
    if (is_voiced(p.phone) &&
        (!finite_in(p.f0_start, kMinF0, kMaxF0) || !finite_in(p.f0_end, kMinF0, kMaxF0))) {
      fail("F0 outside 20-2000 Hz");
    }
    previous_end = p.end;
  }
}

// The vowel a bout uses most, whose tract shapes its voiceless syllables; ax if it has none.
Phone bout_vowel(const LaughPlan& plan, int syllable) {
  if (syllable < 0 || syllable >= static_cast<int>(plan.syllables.size())) return Phone::Ax;
  const int bout = plan.syllables[static_cast<std::size_t>(syllable)].bout;
  std::array<int, static_cast<std::size_t>(Phone::Hin) + 1> count{};
  for (const PlannedSyllable& s : plan.syllables) {
    if (s.bout == bout && s.voiced && is_vowel(s.nucleus)) {
      ++count[static_cast<std::size_t>(s.nucleus)];
    }
  }
  const auto most = std::max_element(count.begin(), count.end());
  return *most == 0 ? Phone::Ax : static_cast<Phone>(most - count.begin());
}

// Onset /h/ (followed by its syllable's voiced nucleus) or a voiceless syllable of its own.
void sound_h(const LaughPlan& plan, std::size_t i, PhoneSound& s) {
  const PlannedPhone& p = plan.phones[i];
  s.source = Source::Breath;
  const bool onset = i + 1 < plan.phones.size() && is_voiced(plan.phones[i + 1].phone) &&
                     plan.phones[i + 1].syllable == p.syllable &&
                     plan.phones[i + 1].start - p.end < 1e-9;
  s.envelope = onset ? onset_envelope : voiceless_envelope;
  s.tail = onset;
  // /h/ is the tract of the sound it leads into, with the glottis open.
  s.tract = aspirated(tract_shape(onset ? plan.phones[i + 1].phone : bout_vowel(plan, p.syllable)));
  s.has_tract = true;
}

std::vector<PhoneSound> score(const LaughPlan& plan, double sample_rate, std::size_t samples) {
  const auto sample_at = [&](double t) {
    return std::min(samples, static_cast<std::size_t>(std::max(0.0, std::round(t * sample_rate))));
  };
  std::vector<PhoneSound> sounds(plan.phones.size());
  for (std::size_t i = 0; i < plan.phones.size(); ++i) {
    const PlannedPhone& p = plan.phones[i];
    PhoneSound& s = sounds[i];
    s.start = p.start;
    s.duration = p.end - p.start;
    s.begin = sample_at(p.start);
    s.end = sample_at(p.end);
    s.level = p.level;
    if (is_voiced(p.phone)) {
      s.source = Source::Voice;
      s.envelope = nucleus_envelope;
      s.tract = tract_shape(p.phone);
      s.has_tract = true;
      const double voice = voice_loudness(s.tract, std::sqrt(p.f0_start * p.f0_end));
      s.loudness = kVoiceRms * voice;
      const double hnr = p.phone == Phone::M ? kNasalHnrDb : kVowelHnrDb;
      s.aspiration = std::pow(10.0, -hnr / 20) * noise_loudness(s.tract) / voice;
    } else if (p.phone == Phone::H) {
      sound_h(plan, i, s);
      s.loudness = kBreathRms * noise_loudness(s.tract);
    } else if (p.phone == Phone::Hin) {
      s.source = Source::Inhale;
    }
  }
  // Through silences and inhalations the tract already takes the shape of what comes next.
  TractShape next = tract_shape(Phone::Ax);
  for (auto s = sounds.rbegin(); s != sounds.rend(); ++s) {
    if (s->has_tract) next = s->tract;
    s->tract = next;
  }
  return sounds;
}

// Per sample, the gains of the glottal pulses, of the glottal aspiration and of /h/ breath.
struct GainTracks {
  std::vector<float> voice, aspiration, breath;
};

GainTracks gain_tracks(const std::vector<PhoneSound>& sounds, double sample_rate,
                       std::size_t samples) {
  GainTracks g{std::vector<float>(samples), std::vector<float>(samples),
               std::vector<float>(samples)};
  const auto time_of = [&](std::size_t i) { return static_cast<double>(i) / sample_rate; };
  for (const PhoneSound& s : sounds) {
    if (s.source != Source::Voice && s.source != Source::Breath) continue;
    std::vector<float>& track = s.source == Source::Voice ? g.voice : g.breath;
    for (std::size_t i = s.begin; i < s.end; ++i) {
      const double gain = s.level * s.loudness * s.envelope(time_of(i) - s.start, s.duration);
      track[i] += static_cast<float>(gain);
      if (s.source == Source::Voice) g.aspiration[i] += static_cast<float>(gain * s.aspiration);
    }
    if (!s.tail) continue;
    const double end = s.start + s.duration;
    const std::size_t tail_end = std::min(
        samples, s.end + static_cast<std::size_t>(std::ceil(kOnsetTailSeconds * sample_rate)));
    for (std::size_t i = s.end; i < tail_end; ++i) {
      track[i] += static_cast<float>(s.level * s.loudness * onset_tail(time_of(i) - end));
    }
  }
  return g;
}

bool block_is_silent(const GainTracks& gains, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    if (gains.voice[i] > 0 || gains.breath[i] > 0) return false;
  }
  return true;
}

// The voice and breath through the vocal tract. Most of a laugh recording is silence, where the
// tract, once its ringing has died away, is skipped; it then takes the shape of the next sound
// at once, as the gliding would have done anyway.
std::vector<double> exhalations(const LaughPlan& plan, const std::vector<PhoneSound>& sounds,
                                double sample_rate, std::size_t samples, Rng& rng) {
  const GainTracks gains = gain_tracks(sounds, sample_rate, samples);
  const double noise_scale = std::sqrt(sample_rate / kReferenceRate);
  const auto block =
      static_cast<std::size_t>(std::max(1.0, std::round(kBlockSeconds * sample_rate)));
  const double block_seconds = static_cast<double>(block) / sample_rate;
  GlottalSource glottis(sample_rate);
  VocalTract tract(sample_rate, sounds.empty() ? tract_shape(Phone::Ax) : sounds.front().tract);
  std::vector<double> out(samples);
  double quiet_seconds = kRingSeconds;
  std::size_t k = 0;
  for (std::size_t begin = 0; begin < samples; begin += block) {
    const std::size_t end = std::min(samples, begin + block);
    while (k + 1 < sounds.size() && sounds[k].end <= begin) ++k;
    const bool silent = block_is_silent(gains, begin, end);
    const bool resuming = quiet_seconds >= kRingSeconds;
    if (silent && resuming) continue;
    quiet_seconds = silent ? quiet_seconds + block_seconds : 0.0;
    if (!sounds.empty()) tract.glide(sounds[k].tract, resuming ? kRingSeconds : block_seconds);
    for (std::size_t i = begin; i < end; ++i) {
      double x = 0;
      if (gains.voice[i] > 0) {
        const double f0 = plan.f0_at(static_cast<double>(i) / sample_rate);
        if (f0 > 0) {
          const GlottalSample g = glottis.next(f0, rng);
          x += gains.voice[i] * g.voice + gains.aspiration[i] * g.aspiration;
        }
      }
      if (gains.breath[i] > 0) x += gains.breath[i] * noise_scale * rng.normal();
      out[i] = tract.process(x);
    }
  }
  return out;
}

void add_inhalations(const std::vector<PhoneSound>& sounds, double sample_rate,
                     std::vector<double>& out, Rng& rng) {
  for (const PhoneSound& s : sounds) {
    if (s.source != Source::Inhale) continue;
    const std::vector<double> breath =
        synthesize_inhalation(s.end - s.begin, s.level, sample_rate, rng);
    for (std::size_t i = 0; i < breath.size(); ++i) out[s.begin + i] += breath[i];
  }
}

float limit(double x) {
  const double magnitude = std::abs(x);
  if (magnitude <= kKnee) return static_cast<float>(x);
  const double room = kCeiling - kKnee;
  return static_cast<float>(std::copysign(kKnee + room * std::tanh((magnitude - kKnee) / room), x));
}

}  // namespace

std::vector<float> synthesize_laugh_voice(const LaughPlan& plan, double sample_rate, Rng& rng) {
  validate(plan, sample_rate);
  const auto samples = static_cast<std::size_t>(std::llround(plan.duration * sample_rate));
  // Separate streams, so that the noise floor does not change when the laugh does.
  Rng voice_rng(rng.next_u64()), inhale_rng(rng.next_u64()), room_rng(rng.next_u64());
  const std::vector<PhoneSound> sounds = score(plan, sample_rate, samples);
  std::vector<double> mix = exhalations(plan, sounds, sample_rate, samples, voice_rng);
  equalize_tract(mix, sample_rate);
  add_inhalations(sounds, sample_rate, mix, inhale_rng);
  RoomNoise room(sample_rate, room_rng);
  std::vector<float> out(samples);
  for (std::size_t i = 0; i < samples; ++i) out[i] = limit(mix[i] + room.next(room_rng));
  return out;
}

}  // namespace lasyn
