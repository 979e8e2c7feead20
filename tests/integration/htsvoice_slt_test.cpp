// .htsvoice files checked against hts_engine 1.10 itself: a voice lasyn writes loads and
// synthesises with the durations and parameters its PDFs imply, and lasyn's tree walk over the
// real cmu_us_slt_arctic_hts voice picks the duration PDFs that hts_engine uses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>
#include <vector>

#include "core/files.hpp"
#include "formats/htsvoice.hpp"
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
using testing_support::run_hts_engine_into;
using testing_support::ScratchDir;

HtsPdf constant_pdf(const std::vector<float>& statics, std::size_t windows, float weight) {
  HtsPdf p;
  p.mean.assign(statics.size() * windows, 0.0f);  // dynamic means 0
  std::copy(statics.begin(), statics.end(), p.mean.begin());
  p.variance.assign(p.mean.size(), 0.01f);
  p.msd_weight = weight;
  return p;
}

// Duration: "C-a" (centre phone a) -> PDF 1, else PDF 2, means chosen to test hts_engine's
// rounding. MCP: the same static mean in every state. LF0: voiced (weight 1) for "C-a", unvoiced
// (weight 0) otherwise.
HtsVoice oracle_voice(bool use_gv) {
  HtsVoice v;
  v.sampling_frequency = 16000;
  v.frame_period = 80;
  v.fullcontext_format = "LASYN";
  v.duration.questions = {{"C-a", {"*-a+*"}}};
  HtsTree dur{2, {"*"}, {{0, {true, 2}, {true, 1}}}, 1};
  v.duration.trees = {dur};
  HtsPdf a, other;
  a.mean = {2.4f, 2.6f, 0.2f, 3.5f, 7.49f};      // -> 2 3 1 4 7
  other.mean = {1.5f, 4.0f, 9.51f, 0.6f, 2.0f};  // -> 2 4 10 1 2
  a.variance = other.variance = {1, 1, 1, 1, 1};
  v.duration.pdfs = {{a, other}};
  const std::vector<std::vector<double>> windows = {{1}, {-0.5, 0, 0.5}, {1, -2, 1}};
  HtsStream mcp{"MCP", 3, false, windows, "ALPHA=0.42", {}, use_gv, {}};
  HtsStream lf0{"LF0", 1, true, windows, "", {}, false, {}};
  for (int state = 2; state <= 6; ++state) {
    HtsTree tree = dur;
    tree.state = state;
    mcp.model.trees.push_back(HtsTree{state, {"*"}, {}, 1});
    mcp.model.pdfs.push_back({constant_pdf({0.3f, -0.2f, 0.05f}, 3, 1)});
    lf0.model.trees.push_back(tree);
    lf0.model.pdfs.push_back({constant_pdf({5.0f}, 3, 1), constant_pdf({5.0f}, 3, 0)});
  }
  lf0.model.questions = v.duration.questions;
  if (use_gv) {
    mcp.gv.pdfs = {{HtsPdf{{0.01f, 0.01f, 0.001f}, {1e-4f, 1e-4f, 1e-6f}, 1}}};
  }
  v.streams = {mcp, lf0};
  return v;
}

// Phone durations in frames from hts_engine's -od label ("start end name", 100 ns units).
std::vector<long> label_frames(const std::filesystem::path& path, double frame_100ns) {
  std::istringstream in(read_file(path));
  std::vector<long> frames;
  long start, end;
  std::string name;
  while (in >> start >> end >> name) frames.push_back(std::lround((end - start) / frame_100ns));
  return frames;
}

long expected_frames(const HtsVoice& v, const std::string& label) {
  long frames = 0;
  for (float mean : hts_pdf(v.duration, 2, label).mean)
    frames += std::max(1L, static_cast<long>(static_cast<double>(mean) + 0.5));
  return frames;
}

std::string write_labels(const ScratchDir& dir, const std::vector<std::string>& labels) {
  std::string text;
  for (std::size_t i = 0; i < labels.size(); ++i)
    text += std::to_string(i * 1000000) + " " + std::to_string((i + 1) * 1000000) + " " +
            labels[i] + "\n";
  write_file(dir / "in.lab", text);
  return (dir / "in.lab").string();
}

TEST(HtsVoiceHtsEngine, SynthesisesFromAVoiceLasynWrote) {
  if (oracle_missing(missing_programs({kHtsEngine}))) return;
  ScratchDir dir("htsvoice_oracle");
  const HtsVoice v = oracle_voice(false);
  write_htsvoice(dir / "v.htsvoice", v);
  const std::vector<std::string> labels = {"x^x-a+b", "a^b-c+d", "b^c-a+x"};
  const auto out =
      run_hts_engine_into(dir.path(), (dir / "v.htsvoice").string(), write_labels(dir, labels));
  ASSERT_EQ(out.run.exit_code, 0) << out.run.err;
  const double frame_100ns = 80 * 1e7 / 16000;
  const std::vector<long> frames = label_frames(out.phones, frame_100ns);
  ASSERT_EQ(frames.size(), 3u) << read_file(out.phones);
  EXPECT_EQ(frames, (std::vector<long>{17, 19, 17}));  // 2+3+1+4+7, 2+4+10+1+2
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(frames[i], expected_frames(v, labels[i]));
  const std::vector<float> mcp = read_float32(out.spectrum);
  const std::vector<float> lf0 = read_float32(out.lf0);
  ASSERT_EQ(mcp.size(), 53u * 3);
  ASSERT_EQ(lf0.size(), 53u);
  for (std::size_t f = 0; f < 53; ++f) {
    EXPECT_NEAR(mcp[3 * f], 0.3f, 1e-5) << f;
    EXPECT_NEAR(mcp[3 * f + 1], -0.2f, 1e-5) << f;
    EXPECT_NEAR(mcp[3 * f + 2], 0.05f, 1e-5) << f;
    const bool voiced = f < 17 || f >= 36;
    if (voiced)
      EXPECT_NEAR(lf0[f], 5.0f, 1e-5) << f;
    else
      EXPECT_LT(lf0[f], -1e9f) << f;  // hts_engine's unvoiced marker
  }
}

TEST(HtsVoiceHtsEngine, LoadsAVoiceWithGlobalVariance) {
  if (oracle_missing(missing_programs({kHtsEngine}))) return;
  ScratchDir dir("htsvoice_oracle_gv");
  const HtsVoice v = oracle_voice(true);
  write_htsvoice(dir / "v.htsvoice", v);
  const auto out = run_hts_engine_into(dir.path(), (dir / "v.htsvoice").string(),
                                       write_labels(dir, {"x^x-a+b", "a^b-c+d"}));
  ASSERT_EQ(out.run.exit_code, 0) << out.run.err;
  EXPECT_EQ(label_frames(out.phones, 50000), (std::vector<long>{17, 19}));
  EXPECT_EQ(read_float32(out.spectrum).size(), 36u * 3);
}

// Full-context labels in the slt voice's HTS_TTS_ENG format, varying the phones and positions so
// that the duration tree sends them to different leaves.
std::vector<std::string> slt_labels() {
  const char* tail =
      "/A:0_0_0/B:1-1-2@1-1&1-4#1-2$1-2!0-1;0-1|ae/C:0+1+2/D:0_0/E:content+1@1+3&1+2#0+1/"
      "F:content_1/G:0_0/H:3=2@1=1|L-L%/I:0=0/J:3+2-1";
  return {"x^pau-hh+ax=l@1_2" + std::string(tail),  "pau^hh-ax+l=ow@1_2" + std::string(tail),
          "hh^ax-l+ow=pau@2_1" + std::string(tail), "ax^l-ow+pau=x@1_1" + std::string(tail),
          "l^ow-pau+x=x@x_x" + std::string(tail),   "pau^s-t+aa=p@1_3" + std::string(tail),
          "s^t-aa+p=pau@2_2" + std::string(tail),   "t^aa-p+pau=x@3_1" + std::string(tail)};
}

TEST(HtsVoiceHtsEngine, WalksTheSltDurationTreeLikeHtsEngine) {
  if (oracle_missing(missing_programs({kHtsEngine}))) return;
  if (oracle_missing(missing_files({kSlt}))) return;
  ScratchDir dir("htsvoice_slt");
  const HtsVoice v = read_htsvoice(kSlt);
  const std::vector<std::string> labels = slt_labels();
  const auto out = run_hts_engine_into(dir.path(), kSlt, write_labels(dir, labels));
  ASSERT_EQ(out.run.exit_code, 0) << out.run.err;
  const std::vector<long> frames = label_frames(out.phones, 160 * 1e7 / 32000);
  ASSERT_EQ(frames.size(), labels.size()) << read_file(out.phones);
  std::set<std::size_t> leaves;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_EQ(frames[i], expected_frames(v, labels[i])) << labels[i];
    leaves.insert(find_hts_pdf(v.duration, 2, labels[i]).pdf);
  }
  EXPECT_GE(leaves.size(), 6u);  // the labels really reach different duration PDFs
}

}  // namespace
}  // namespace lasyn
