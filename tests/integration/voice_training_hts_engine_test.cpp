// A voice lasyn trains, synthesised by hts_engine 1.10 itself: a two-stream voice (a spectrum-like
// MCP stream and an MSD log F0 stream) trained on a synthetic laughter corpus made here, exported
// to .htsvoice, loaded by hts_engine with phoneme alignment (-vp); its -om and -of outputs must
// equal generate_from_voice to within 1e-4, with GV and without, on training utterances and on a
// unit sequence never seen in training (whose contexts only the trees can serve).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <set>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "formats/htk_label.hpp"
#include "formats/htsvoice.hpp"
#include "formats/laughter_context.hpp"
#include "formats/question_file.hpp"
#include "synth/dynamic_features.hpp"
#include "synth/hsmm_training.hpp"
#include "synth/voice_export.hpp"
#include "synth/voice_generation.hpp"
#include "tests/integration/hts_engine_comparison.hpp"
#include "tests/support/command.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/hts_engine_oracle.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;

using testing_support::kHtsEngine;
using testing_support::read_float32;
using testing_support::ScratchDir;

// 5 ms frames at 16 kHz: label times in 100 ns units are whole frames of 50000.
constexpr int kSamplingFrequency = 16000;
constexpr int kFramePeriod = 80;
constexpr std::int64_t kFrameUnits = 50000;
constexpr int kSpectrumSize = 4;
const ContextOptions kAudio{{"sil"}, 0.2};

ObservationLayout layout() { return {{{"MCP", kSpectrumSize, false}, {"LF0", 1, true}}, 3}; }

bool voiced_unit(const std::string& unit) { return unit == "a" || unit == "e"; }

// A unit sequence and the frames of each unit.
struct Transcription {
  std::vector<std::string> units;
  std::vector<int> frames;
};

int unit_frames(Rng& rng, const std::string& unit, bool edge) {
  if (unit == "sil") return edge ? rng.integer(10, 30) : rng.integer(42, 50);
  if (unit == "h") return rng.integer(6, 12);
  if (unit == "hin") return rng.integer(15, 30);
  return rng.integer(10, 28);  // vowels
}

// sil, one or two bouts of h-vowel syllables (each bout mostly on one vowel, sometimes ending in
// an inhalation), separated by a long silence, sil.
Transcription laugh(Rng& rng) {
  std::vector<std::string> units = {"sil"};
  const int bouts = rng.integer(1, 2);
  for (int b = 0; b < bouts; ++b) {
    if (b > 0) units.push_back("sil");
    const std::string vowel = rng.chance(0.5) ? "a" : "e";
    const int syllables = rng.integer(2, 5);
    for (int s = 0; s < syllables; ++s) {
      units.push_back("h");
      units.push_back(rng.chance(0.8) ? vowel : (vowel == "a" ? "e" : "a"));
    }
    if (rng.chance(0.6)) units.push_back("hin");
  }
  units.push_back("sil");
  Transcription t{units, {}};
  for (std::size_t i = 0; i < units.size(); ++i)
    t.frames.push_back(unit_frames(rng, units[i], i == 0 || i + 1 == units.size()));
  return t;
}

std::vector<Label> mono_labels(const Transcription& t) {
  std::vector<Label> labels;
  std::int64_t frame = 0;
  for (std::size_t i = 0; i < t.units.size(); ++i) {
    labels.push_back({frame * kFrameUnits, (frame + t.frames[i]) * kFrameUnits, t.units[i], {}});
    frame += t.frames[i];
  }
  return labels;
}

Eigen::RowVectorXd spectrum_target(const std::string& unit) {
  Eigen::RowVectorXd v(kSpectrumSize);
  if (unit == "sil") v << -1.0, 0.2, 0.0, 0.1;
  if (unit == "h") v << 0.5, -0.6, 0.3, 0.0;
  if (unit == "a") v << 2.0, 0.8, -0.4, 0.3;
  if (unit == "e") v << 1.6, -0.2, 0.6, -0.3;
  if (unit == "hin") v << 0.2, -0.9, -0.5, 0.4;
  return v;
}

// Unit targets with a slope across the unit (so the states differ), smoothed over 5 frames so
// that units glide into one another, plus noise.
Eigen::MatrixXd spectrum_statics(Rng& rng, const Transcription& t) {
  std::vector<Eigen::RowVectorXd> raw;
  for (std::size_t i = 0; i < t.units.size(); ++i) {
    for (int f = 0; f < t.frames[i]; ++f) {
      const double position = (f + 0.5) / t.frames[i] - 0.5;
      Eigen::RowVectorXd v = spectrum_target(t.units[i]);
      v(0) += 0.6 * position;
      v(1) -= 0.4 * position;
      raw.push_back(v);
    }
  }
  const auto n = static_cast<Eigen::Index>(raw.size());
  Eigen::MatrixXd out(n, kSpectrumSize);
  for (Eigen::Index r = 0; r < n; ++r) {
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(kSpectrumSize);
    for (Eigen::Index k = -2; k <= 2; ++k) sum += raw[std::clamp<Eigen::Index>(r + k, 0, n - 1)];
    out.row(r) = sum / 5.0;
    for (int d = 0; d < kSpectrumSize; ++d) out(r, d) += rng.normal(0, 0.03);
  }
  return out;
}

// Per frame, the static log F0 (a rise-fall over each vowel around its own base pitch) or
// nothing.
std::vector<std::optional<double>> lf0_statics(Rng& rng, const Transcription& t) {
  std::vector<std::optional<double>> out;
  for (std::size_t i = 0; i < t.units.size(); ++i) {
    const double base = std::log(rng.uniform(200, 300)) + (t.units[i] == "e" ? 0.05 : 0.0);
    for (int f = 0; f < t.frames[i]; ++f) {
      if (!voiced_unit(t.units[i])) {
        out.push_back(std::nullopt);
        continue;
      }
      const double position = (f + 0.5) / t.frames[i];
      out.push_back(base + 0.08 * std::sin(std::numbers::pi * position) + rng.normal(0, 0.01));
    }
  }
  return out;
}

// Log F0 columns: dynamics within each voiced run (its edge frames repeated), all three columns
// LZERO elsewhere.
Eigen::MatrixXd lf0_columns(const std::vector<std::optional<double>>& lf0) {
  const auto n = static_cast<Eigen::Index>(lf0.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(n, 3, kUnvoicedValue);
  for (Eigen::Index start = 0; start < n;) {
    if (!lf0[start]) {
      ++start;
      continue;
    }
    Eigen::Index end = start;
    while (end < n && lf0[end]) ++end;
    Eigen::MatrixXd run(end - start, 1);
    for (Eigen::Index r = start; r < end; ++r) run(r - start, 0) = *lf0[r];
    out.middleRows(start, end - start) = append_dynamic_features(run);
    start = end;
  }
  return out;
}

struct Corpus {
  TrainingData data;
  std::vector<Transcription> transcriptions;
};

Corpus make_corpus(int utterances, std::uint64_t seed) {
  const Rng root(seed);
  Corpus corpus;
  corpus.data.layout = layout();
  for (int u = 0; u < utterances; ++u) {
    Rng rng = root.fork(static_cast<std::uint64_t>(u));
    const Transcription t = laugh(rng);
    const std::string name = "laugh" + std::to_string(u);
    const Eigen::MatrixXd spectrum = append_dynamic_features(spectrum_statics(rng, t));
    const Eigen::MatrixXd lf0 = lf0_columns(lf0_statics(rng, t));
    TrainingUtterance utt{name, Eigen::MatrixXd(spectrum.rows(), spectrum.cols() + 3), {}};
    utt.frames << spectrum, lf0;
    int frame = 0;
    for (int f : t.frames) {
      utt.label_starts.push_back(frame);
      frame += f;
    }
    corpus.data.utterances.push_back(std::move(utt));
    corpus.data.units.push_back(t.units);
    corpus.data.contexts.push_back(full_context_names(mono_labels(t), kAudio, name));
    corpus.transcriptions.push_back(t);
  }
  return corpus;
}

struct Trained {
  Corpus corpus;
  TrainedVoice trained;
  HtsVoice voice;
};

const Trained& trained() {
  static const Trained t = [] {
    Trained out{make_corpus(30, 2024), {}, {}};
    out.trained = train_voice(out.corpus.data, laughter_questions(out.corpus.data.contexts), {});
    VoiceExportOptions settings;
    settings.sampling_frequency = kSamplingFrequency;
    settings.frame_period = kFramePeriod;
    settings.comment = "voice_training_hts_engine_test";
    // hts_engine reads ALPHA (and GAMMA, LN_GAIN) from the first stream's OPTION; 0.42 is the
    // usual all-pass constant at 16 kHz.
    settings.stream_options = {"ALPHA=0.42", ""};
    out.voice = export_voice(out.trained, settings);
    return out;
  }();
  return t;
}

// A unit sequence the corpus generator never makes: a bout opening on an inhalation, vowels
// without h between them, an h ending the bout.
Transcription unseen_sequence() {
  return {{"sil", "hin", "e", "a", "h", "e", "h", "h", "a", "e", "h", "sil"},
          {14, 22, 18, 12, 7, 25, 6, 9, 30, 11, 8, 20}};
}

struct Oracle {
  std::vector<Label> durations;  // -od
  std::vector<float> mcp, lf0;
  std::size_t wav_bytes = 0;
};

Oracle run_hts_engine(const ScratchDir& dir, const std::filesystem::path& voice,
                      const std::vector<Label>& labels) {
  write_labels(dir / "in.lab", labels);
  // No -s or -p: hts_engine must take 16 kHz and 5 ms frames from the voice's [GLOBAL].
  const auto out = testing_support::run_hts_engine_into(dir.path(), voice.string(), dir / "in.lab",
                                                        "-vp -ow " + (dir / "out.wav").string());
  EXPECT_EQ(out.run.exit_code, 0) << out.run.err;
  if (out.run.exit_code != 0) return {};
  return {read_labels(out.phones), read_float32(out.spectrum), read_float32(out.lf0),
          static_cast<std::size_t>(std::filesystem::file_size(dir / "out.wav"))};
}

// Frame counts equal, every -om value and every voiced -of value within 1e-4, voicing identical,
// -od ends at the label ends, and a whole waveform. Returns the number of voiced frames.
int expect_matches(const Oracle& o, const GeneratedParameters& g, const std::vector<Label>& in) {
  const Eigen::MatrixXd& mcp = g.streams.at(0);
  const Eigen::MatrixXd& lf0 = g.streams.at(1);
  const std::int64_t frames = in.back().end / kFrameUnits;
  EXPECT_EQ(mcp.rows(), frames);
  EXPECT_EQ(lf0.rows(), frames);
  EXPECT_EQ(o.mcp.size(), static_cast<std::size_t>(frames * kSpectrumSize));
  EXPECT_EQ(o.lf0.size(), static_cast<std::size_t>(frames));
  EXPECT_EQ(o.wav_bytes, 44 + static_cast<std::size_t>(frames * kFramePeriod * 2));
  EXPECT_EQ(o.durations.size(), in.size());
  for (std::size_t i = 0; i < o.durations.size() && i < in.size(); ++i)
    EXPECT_EQ(o.durations[i].end, in[i].end) << i;
  return testing_support::expect_parameters_match(g, o.mcp, o.lf0, kSpectrumSize, "mcp");
}

std::vector<Label> test_labels(const Transcription& t, const std::string& name) {
  return full_context_labels(mono_labels(t), kAudio, name);
}

// Two training utterances and the unseen sequence, each through hts_engine and lasyn.
void compare_all(const std::filesystem::path& voice_file, const HtsVoice& voice,
                 const GenerationOptions& options, const std::string& name) {
  const std::vector<std::pair<std::string, Transcription>> cases = {
      {"train0", trained().corpus.transcriptions[0]},
      {"train7", trained().corpus.transcriptions[7]},
      {"unseen", unseen_sequence()}};
  for (const auto& [case_name, transcription] : cases) {
    SCOPED_TRACE(name + "/" + case_name);
    ScratchDir dir("voice_training_hts_" + name + "_" + case_name);
    const std::vector<Label> labels = test_labels(transcription, case_name);
    const Oracle o = run_hts_engine(dir, voice_file, labels);
    const GeneratedParameters g = generate_from_voice(voice, labels, options);
    std::cout << name << " " << case_name << ":\n";
    const int voiced = expect_matches(o, g, labels);
    // Both voicing cases are exercised.
    EXPECT_GT(voiced, 20);
    EXPECT_LT(voiced, static_cast<int>(g.voiced[1].size()) - 20);
  }
}

TEST(VoiceTrainingHtsEngine, TrainedVoiceIsNotTrivialAndRoundTrips) {
  const HtsVoice& voice = trained().voice;
  EXPECT_TRUE(trained().trained.failed.empty());
  ScratchDir dir("voice_training_roundtrip");
  write_htsvoice(dir / "laugh.htsvoice", voice);
  EXPECT_EQ(read_htsvoice(dir / "laugh.htsvoice"), voice);

  ASSERT_EQ(voice.streams.size(), 2u);
  EXPECT_TRUE(voice.streams[0].use_gv);
  EXPECT_TRUE(voice.streams[1].use_gv);
  EXPECT_TRUE(voice.streams[1].is_msd);
  int split_trees = 0;
  for (const HtsStream& s : voice.streams)
    for (const HtsTree& tree : s.model.trees) split_trees += tree.nodes.empty() ? 0 : 1;
  EXPECT_GT(split_trees, 5);
  std::cout << split_trees << " of 10 state trees split; PDFs per state, MCP:";
  for (const auto& pdfs : voice.streams[0].model.pdfs) std::cout << " " << pdfs.size();
  std::cout << ", LF0:";
  for (const auto& pdfs : voice.streams[1].model.pdfs) std::cout << " " << pdfs.size();
  std::cout << "; durations: " << voice.duration.pdfs[0].size() << "\n";
  EXPECT_FALSE(voice.duration.trees.at(0).nodes.empty());

  // Every training context: voiced states in vowels, unvoiced ones elsewhere.
  const auto& contexts = trained().corpus.data.contexts;
  for (const auto& utterance : contexts)
    for (const std::string& context : utterance)
      for (int state = 2; state <= 6; ++state) {
        const float w = hts_pdf(voice.streams[1].model, state, context).msd_weight;
        if (voiced_unit(context_unit(context)))
          EXPECT_GT(w, 0.95f) << context << " state " << state;
        else
          EXPECT_LT(w, 0.05f) << context << " state " << state;
      }

  // The unseen sequence really has contexts the training data lack.
  std::set<std::string> seen;
  for (const auto& utterance : contexts) seen.insert(utterance.begin(), utterance.end());
  int unseen = 0;
  for (const Label& l : test_labels(unseen_sequence(), "unseen")) unseen += !seen.count(l.name);
  EXPECT_GT(unseen, 5);
}

TEST(VoiceTrainingHtsEngine, HtsEngineMatchesWithGv) {
  if (oracle_missing(missing_programs({kHtsEngine}))) return;
  ScratchDir dir("voice_training_gv_voice");
  write_htsvoice(dir / "laugh.htsvoice", trained().voice);
  compare_all(dir / "laugh.htsvoice", trained().voice, {}, "gv");
}

// hts_engine has no switch for GV: it runs on a copy of the voice with USE_GV off.
TEST(VoiceTrainingHtsEngine, HtsEngineMatchesWithoutGv) {
  if (oracle_missing(missing_programs({kHtsEngine}))) return;
  ScratchDir dir("voice_training_nogv_voice");
  const HtsVoice copy = testing_support::without_gv(trained().voice);
  write_htsvoice(dir / "nogv.htsvoice", copy);
  GenerationOptions options;
  options.use_gv = false;
  compare_all(dir / "nogv.htsvoice", copy, options, "nogv");
  // GV moves both streams well beyond the tolerance, so the two comparisons can tell it.
  const std::vector<Label> labels = test_labels(unseen_sequence(), "unseen");
  const GeneratedParameters with = generate_from_voice(trained().voice, labels);
  const GeneratedParameters without = generate_from_voice(copy, labels, options);
  EXPECT_GT((with.streams[0] - without.streams[0]).cwiseAbs().maxCoeff(), 0.01);
  double lf0_change = 0;
  for (Eigen::Index t = 0; t < with.streams[1].rows(); ++t)
    if (with.voiced[1][t])
      lf0_change = std::max(lf0_change, std::abs(with.streams[1](t, 0) - without.streams[1](t, 0)));
  EXPECT_GT(lf0_change, 0.001);
  std::cout << "GV changes mcp by up to "
            << (with.streams[0] - without.streams[0]).cwiseAbs().maxCoeff()
            << ", voiced lf0 by up to " << lf0_change << "\n";
}

}  // namespace
}  // namespace lasyn
