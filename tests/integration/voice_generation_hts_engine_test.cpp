// generate_from_voice against hts_engine 1.10 itself on the cmu_us_slt_arctic_hts voice: the
// state durations of its trace (-ot), the spectrum (-om) and log F0 (-of) it writes, with and
// without phoneme alignment (-vp), with GV weights (-jm, -jf), another voicing threshold (-u),
// another speed (-r), and without GV (a copy of the voice whose USE_GV flags are off).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <regex>
#include <sstream>

#include "core/files.hpp"
#include "formats/htk_label.hpp"
#include "formats/htsvoice.hpp"
#include "synth/voice_generation.hpp"
#include "tests/integration/hts_engine_comparison.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/hts_engine_oracle.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_files;
using testing_support::missing_programs;
using testing_support::oracle_missing;

using testing_support::kHtsEngine;
using testing_support::kSlt;
using testing_support::read_float32;
using testing_support::ScratchDir;

// Marks the test when hts_engine or the slt voice is absent (see oracles.hpp).
bool oracles_missing() {
  return oracle_missing(missing_programs({kHtsEngine})) || oracle_missing(missing_files({kSlt}));
}

const HtsVoice& slt() {
  static const HtsVoice voice = read_htsvoice(kSlt);
  return voice;
}

// "hello world" in the voice's HTS_TTS_ENG format: syllables hh-ax (unstressed), l-ow and
// w-er-l-d (stressed, accented), two content words, one phrase. `utterance` is the J field.
std::vector<std::string> hello_world(const std::string& utterance = "3+2-1") {
  const std::string j = "/J:" + utterance;
  const std::string none = "/B:x-x-x@x-x&x-x#x-x$x-x!x-x;x-x|x";
  const std::string hel =
      "/A:0_0_0/B:0-0-2@1-2&1-3#0-2$0-2!0-1;0-1|ax/C:1+1+2/D:0_0/E:content+2@1+2&0+1#0+1/"
      "F:content_1/G:0_0/H:3=2@1=1|L-L%/I:0=0" +
      j;
  const std::string lo =
      "/A:0_0_2/B:1-1-2@2-1&2-2#0-1$0-1!0-1;0-1|ow/C:1+1+4/D:0_0/E:content+2@1+2&0+1#0+1/"
      "F:content_1/G:0_0/H:3=2@1=1|L-L%/I:0=0" +
      j;
  const std::string world =
      "/A:1_1_2/B:1-1-4@1-1&3-1#1-0$1-0!1-0;1-0|er/C:0+0+0/D:content_2/E:content+1@2+1&1+0#1+0/"
      "F:0_0/G:0_0/H:3=2@1=1|L-L%/I:0=0" +
      j;
  return {"x^x-pau+hh=ax@x_x/A:0_0_0" + none +
              "/C:0+0+2/D:0_0/E:x+x@x+x&x+x#x+x/F:content_2/G:0_0/" + "H:x=x@1=1|0/I:3=2" + j,
          "x^pau-hh+ax=l@1_2" + hel,
          "pau^hh-ax+l=ow@2_1" + hel,
          "hh^ax-l+ow=w@1_2" + lo,
          "ax^l-ow+w=er@2_1" + lo,
          "l^ow-w+er=l@1_4" + world,
          "ow^w-er+l=d@2_3" + world,
          "w^er-l+d=pau@3_2" + world,
          "er^l-d+pau=x@4_1" + world,
          "l^d-pau+x=x@x_x/A:1_1_4" + none + "/C:x+x+x/D:content_1/E:x+x@x+x&x+x#x+x/F:x_x/G:3_2/" +
              "H:x=x@1=1|0/I:0=0" + j};
}

// Times in 100 ns units, several of them between frames (a frame is 50000 units) so that the
// rounding of label ends matters.
std::vector<Label> timed(const std::vector<std::string>& names) {
  static const std::int64_t ends[] = {3127000, 3712000, 4430000, 5226000,  7013000,
                                      7790000, 9024000, 9730000, 10480000, 13999000};
  std::vector<Label> labels;
  std::int64_t start = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::int64_t end = ends[i % 10] + static_cast<std::int64_t>(i / 10) * 14000000;
    labels.push_back({start, end, names[i], {}});
    start = end;
  }
  return labels;
}

// Per-state durations from hts_engine's trace: "    Length  ->  N(frames)" under each state.
std::vector<int> traced_durations(const std::filesystem::path& path) {
  static const std::regex line(R"(^\s+Length\s+->\s+(\d+)\(frames\))");
  std::istringstream in(read_file(path));
  std::vector<int> durations;
  std::smatch m;
  for (std::string text; std::getline(in, text);) {
    if (std::regex_search(text, m, line)) durations.push_back(std::stoi(m[1]));
  }
  return durations;
}

struct Oracle {
  std::vector<int> durations;
  std::vector<Label> phones;  // -od
  std::vector<float> mgc, lf0;
};

Oracle run_hts_engine(const ScratchDir& dir, const std::string& voice,
                      const std::vector<Label>& labels, const std::string& options) {
  write_labels(dir / "in.lab", labels);
  const auto out = testing_support::run_hts_engine_into(
      dir.path(), voice, dir / "in.lab", options + " -ot " + (dir / "trace.txt").string());
  EXPECT_EQ(out.run.exit_code, 0) << out.run.err;
  return {traced_durations(dir / "trace.txt"), read_labels(out.phones), read_float32(out.spectrum),
          read_float32(out.lf0)};
}

// Durations identical (per state, and per phone in -od), every spectrum value and every voiced
// log F0 within 1e-4, the voicing identical. Returns the number of voiced frames.
int expect_matches(const Oracle& o, const GeneratedParameters& g, std::size_t labels) {
  EXPECT_EQ(g.state_durations, o.durations);
  EXPECT_EQ(o.phones.size(), labels);
  const std::int64_t frame_units = 50000;  // 160 samples at 32 kHz
  std::int64_t frame = 0;
  for (std::size_t i = 0; i < o.phones.size() && (i + 1) * 5 <= g.state_durations.size(); ++i) {
    for (std::size_t s = 0; s < 5; ++s) frame += g.state_durations[i * 5 + s];
    EXPECT_EQ(o.phones[i].end, frame * frame_units) << i;
  }
  return testing_support::expect_parameters_match(g, o.mgc, o.lf0, 45, "mgc");
}

double largest_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

void compare(const std::string& name, const std::vector<Label>& labels, const std::string& args,
             const GenerationOptions& options, const std::string& voice = kSlt) {
  SCOPED_TRACE(name);
  ScratchDir dir("voice_generation_" + name);
  const Oracle o = run_hts_engine(dir, voice, labels, args);
  const GeneratedParameters g = generate_from_voice(slt(), labels, options);
  std::cout << name << ":\n";
  const int voiced = expect_matches(o, g, labels.size());
  EXPECT_GT(voiced, 50);  // the words are voiced, the pauses not: both cases are exercised
  EXPECT_LT(voiced, static_cast<int>(g.voiced[1].size()) - 50);
}

TEST(VoiceGenerationHtsEngine, AlignedWithGv) {
  if (oracles_missing()) return;
  compare("aligned_gv", timed(hello_world()), "-vp", {});
}

TEST(VoiceGenerationHtsEngine, AlignedWithGvWeightsAndThreshold) {
  if (oracles_missing()) return;
  GenerationOptions o;
  o.gv_weights = {0.6, 1.4};
  o.msd_threshold = 0.3;
  compare("aligned_weights", timed(hello_world()), "-vp -jm 0.6 -jf 1.4 -u 0.3", o);
  o.gv_weights = {0.0, 0.0};
  o.msd_threshold = 0.5;
  compare("aligned_weights_zero", timed(hello_world()), "-vp -jm 0 -jf 0", o);
  const std::vector<Label> labels = timed(hello_world());
  EXPECT_GT(largest_difference(generate_from_voice(slt(), labels, o).streams[0],
                               generate_from_voice(slt(), labels).streams[0]),
            0.05);
}

// hts_engine has no switch for GV: it runs on a copy of the voice with USE_GV off.
TEST(VoiceGenerationHtsEngine, AlignedWithoutGv) {
  if (oracles_missing()) return;
  ScratchDir dir("voice_generation_nogv_voice");
  write_htsvoice(dir / "nogv.htsvoice", testing_support::without_gv(slt()));
  GenerationOptions o;
  o.use_gv = false;
  compare("aligned_no_gv", timed(hello_world()), "-vp", o, (dir / "nogv.htsvoice").string());
  // GV moves the spectrum well beyond the tolerance, so the comparisons above can tell it.
  const std::vector<Label> labels = timed(hello_world());
  EXPECT_GT(largest_difference(generate_from_voice(slt(), labels, o).streams[0],
                               generate_from_voice(slt(), labels).streams[0]),
            0.05);
}

TEST(VoiceGenerationHtsEngine, UnalignedDefaultDurations) {
  if (oracles_missing()) return;
  GenerationOptions o;
  o.use_alignment = false;
  compare("unaligned", timed(hello_world()), "", o);
  o.speed = 1.3;
  compare("unaligned_speed", timed(hello_world()), "-r 1.3", o);
}

// The GV PDFs depend on the utterance's size (J); hts_engine takes them from the first label
// only, so a first label claiming a longer utterance changes both streams' GV.
TEST(VoiceGenerationHtsEngine, TheFirstLabelChoosesTheGv) {
  if (oracles_missing()) return;
  std::vector<std::string> names = hello_world();
  names[0] = hello_world("14+8-2")[0];
  EXPECT_NE(find_hts_pdf(slt().streams[0].gv, 2, names[0]),
            find_hts_pdf(slt().streams[0].gv, 2, names[1]));
  EXPECT_NE(find_hts_pdf(slt().streams[1].gv, 2, names[0]),
            find_hts_pdf(slt().streams[1].gv, 2, names[1]));
  compare("first_label_gv", timed(names), "-vp", {});
}

// A long utterance (the phrase 40 times over: 56 s, 11200 frames of 5 ms), also checked
// against hts_engine; prints generation speed.
TEST(VoiceGenerationHtsEngine, LongUtteranceAndSpeed) {
  if (oracles_missing()) return;
  std::vector<std::string> names;
  for (int i = 0; i < 40; ++i) {
    for (const std::string& n : hello_world("120+80-40")) names.push_back(n);
  }
  const std::vector<Label> labels = timed(names);
  compare("long", labels, "-vp", {});
  const auto start = std::chrono::steady_clock::now();
  const GeneratedParameters g = generate_from_voice(slt(), labels);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "generation: " << g.streams[0].rows() << " frames (" << labels.size()
            << " labels) in " << seconds << " s: " << g.streams[0].rows() / seconds
            << " frames/s\n";
}

}  // namespace
}  // namespace lasyn
