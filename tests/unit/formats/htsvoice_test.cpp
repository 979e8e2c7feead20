#include "formats/htsvoice.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <regex>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
#include "tests/support/hts_engine_oracle.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::kSlt;
using testing_support::missing_files;
using testing_support::oracle_missing;
using testing_support::ScratchDir;

using ::testing::HasSubstr;

HtsPdf pdf(std::vector<float> mean, float variance, float weight = 1.0f) {
  HtsPdf p;
  p.variance.assign(mean.size(), variance);
  p.mean = std::move(mean);
  p.msd_weight = weight;
  return p;
}

// A two-node tree for `state`: "C-a" yes -> PDF 1; no -> "L-b" yes -> PDF 2, no -> PDF 3.
HtsTree two_question_tree(int state) {
  HtsTree t;
  t.state = state;
  t.patterns = {"*"};
  t.nodes = {{0, {false, 1}, {true, 1}}, {1, {true, 3}, {true, 2}}};
  return t;
}

std::vector<HtsQuestion> questions() { return {{"C-a", {"*-a+*"}}, {"L-b", {"b^*", "*^b-*"}}}; }

// Three states, MCP (2 coefficients, no MSD, GV) and LF0 (MSD, no GV), three windows each.
HtsVoice synthetic_voice() {
  HtsVoice v;
  v.num_states = 3;
  v.sampling_frequency = 16000;
  v.frame_period = 80;
  v.fullcontext_format = "LASYN";
  v.fullcontext_version = "1.0";
  v.gv_off_context = {"*-sil+*"};
  v.comment = "synthetic test voice";
  v.duration.questions = questions();
  v.duration.trees = {two_question_tree(2)};
  v.duration.pdfs = {{pdf({1, 2, 3}, 0.5f), pdf({4, 5, 6}, 1.5f), pdf({2.4f, 0.2f, 7.5f}, 2)}};
  const std::vector<std::vector<double>> windows = {{1}, {-0.5, 0, 0.5}, {1, -2, 1}};
  HtsStream mcp{"MCP", 2, false, windows, "ALPHA=0.42", {}, true, {}};
  HtsStream lf0{"LF0", 1, true, windows, "", {}, false, {}};
  for (HtsStream* s : {&mcp, &lf0}) {
    s->model.questions = questions();
    for (int state = 2; state <= 4; ++state) {
      s->model.trees.push_back(two_question_tree(state));
      std::vector<HtsPdf> group;
      for (int k = 0; k < 3; ++k) {
        std::vector<float> mean(s->vector_length * 3);
        for (std::size_t i = 0; i < mean.size(); ++i) mean[i] = 0.25f * state + k - 0.5f * i;
        group.push_back(pdf(mean, 0.1f * (k + 1), s->is_msd ? 0.5f * k : 1.0f));
      }
      s->model.pdfs.push_back(group);
    }
  }
  mcp.gv.trees = {HtsTree{2, {"*"}, {}, 1}};
  mcp.gv.pdfs = {{pdf({0.01f, 0.02f}, 1e-4f)}};
  v.streams = {mcp, lf0};
  return v;
}

std::uint32_t u32_at(const std::string& bytes, std::size_t offset) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + offset, 4);
  return v;
}

TEST(HtsVoice, RoundTripsASyntheticVoice) {
  const HtsVoice v = synthetic_voice();
  const std::string bytes = format_htsvoice(v);
  EXPECT_EQ(parse_htsvoice(bytes, "v.htsvoice"), v);
  EXPECT_EQ(format_htsvoice(parse_htsvoice(bytes, "v.htsvoice")), bytes);
}

TEST(HtsVoice, WritesTheDurationPdfsInHtsEngineLayout) {
  const std::string bytes = format_htsvoice(synthetic_voice());
  EXPECT_THAT(bytes, HasSubstr("\n[POSITION]\nDURATION_PDF:0-75\nDURATION_TREE:76-"));
  const std::size_t data = bytes.find("[DATA]\n") + 7;
  // 1 tree -> 1 count, then 3 PDFs of 3 means + 3 variances: 4 + 3 * 24 = 76 bytes.
  EXPECT_EQ(u32_at(bytes, data), 3u);
  EXPECT_EQ(std::bit_cast<float>(u32_at(bytes, data + 4)), 1.0f);   // PDF 1 mean[0]
  EXPECT_EQ(std::bit_cast<float>(u32_at(bytes, data + 16)), 0.5f);  // PDF 1 variance[0]
  EXPECT_EQ(std::bit_cast<float>(u32_at(bytes, data + 28)), 4.0f);  // PDF 2 mean[0]
  // The LF0 PDFs carry 3 means, 3 variances and the MSD weight: 3 trees x (4 + 3 x 28) bytes.
  const std::size_t key = bytes.find("STREAM_PDF[LF0]:");
  const std::size_t first = std::stoul(bytes.substr(key + 16));
  const std::size_t last = std::stoul(bytes.substr(bytes.find('-', key) + 1));
  EXPECT_EQ(last - first + 1, 3 * 4 + 9 * 28u);
  EXPECT_EQ(std::bit_cast<float>(u32_at(bytes, data + first + 12 + 24)), 0.0f);  // weight, PDF 1
  EXPECT_EQ(std::bit_cast<float>(u32_at(bytes, data + first + 12 + 52)), 0.5f);  // weight, PDF 2
}

TEST(HtsVoice, WritesTreesAsHtsText) {
  const std::string bytes = format_htsvoice(synthetic_voice());
  EXPECT_THAT(bytes, HasSubstr("QS \"L-b\" { \"b^*\",\"*^b-*\" }\n"));
  EXPECT_THAT(bytes, HasSubstr("{*}[3]\n{\n   0 \"C-a\" -1 \"mcp_s3_1\"\n"
                               "   -1 \"L-b\" \"mcp_s3_3\" \"mcp_s3_2\"\n}\n"));
  EXPECT_THAT(bytes, HasSubstr("STREAM_WIN[LF0]:"));
  EXPECT_THAT(bytes, HasSubstr("3 -0.5 0 0.5\n"));
}

// A reference matcher: the pattern turned into an ECMAScript regular expression.
bool regex_match_glob(const std::string& label, const std::string& pattern) {
  std::string re;
  for (char c : pattern)
    re += c == '*' ? ".*" : c == '?' ? "." : c == '-' ? "\\-" : std::string(1, c);
  return std::regex_match(label, std::regex(re));
}

TEST(HtsVoice, PatternMatchingAgreesWithRegularExpressions) {
  Rng rng(7);
  const std::string alphabet = "ab-*?";
  int matches = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string label, pattern;
    for (int i = static_cast<int>(rng.integer(0, 8)); i > 0; --i)
      label += alphabet[rng.integer(0, 2)];
    for (int i = static_cast<int>(rng.integer(0, 6)); i > 0; --i)
      pattern += alphabet[rng.integer(0, 4)];
    const bool expected = regex_match_glob(label, pattern);
    ASSERT_EQ(hts_pattern_match(label, pattern), expected) << label << " ~ " << pattern;
    matches += expected;
  }
  EXPECT_GT(matches, 300);
  EXPECT_LT(matches, 2700);
}

TEST(HtsVoice, WalksTreesLikeHtsEngine) {
  const HtsVoice v = synthetic_voice();
  EXPECT_EQ(find_hts_pdf(v.duration, 2, "x^x-a+b"), (HtsPdfRef{0, 0}));  // C-a yes
  EXPECT_EQ(find_hts_pdf(v.duration, 2, "b^x-c+b"), (HtsPdfRef{0, 1}));  // no, L-b yes
  EXPECT_EQ(find_hts_pdf(v.duration, 2, "x^x-c+b"), (HtsPdfRef{0, 2}));  // no, no
  EXPECT_EQ(find_hts_pdf(v.streams[1].model, 4, "x^b-c+d"), (HtsPdfRef{2, 1}));
  EXPECT_EQ(hts_pdf(v.streams[0].model, 3, "x^x-c+b").mean[0], 0.75f + 2);
  EXPECT_EQ(find_hts_pdf(v.streams[0].gv, 2, "anything"), (HtsPdfRef{0, 0}));
  EXPECT_THROW(find_hts_pdf(v.duration, 3, "x^x-a+b"), Error);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string parse_error(const std::string& bytes) {
  try {
    parse_htsvoice(bytes, "v.htsvoice");
  } catch (const Error& e) {
    return e.what();
  }
  return "(parsed)";
}

TEST(HtsVoice, RejectsBrokenHeads) {
  const std::string good = format_htsvoice(synthetic_voice());
  const std::size_t data = good.find("[DATA]\n") + 7;
  const std::string range = "DURATION_PDF:0-75";
  const std::pair<std::string, std::string> cases[] = {
      {"", "v.htsvoice:0: expected [GLOBAL]"},
      {replaced(good, "[GLOBAL]", "[GLOBE]"), "v.htsvoice:1: expected [GLOBAL]"},
      {good.substr(0, data - 7), "missing [DATA] line"},
      {replaced(good, "NUM_STATES:3", "NUM_STATES:x"), "v.htsvoice:5: NUM_STATES: bad number"},
      {replaced(good, "NUM_STREAMS:2", "NUM_STREAMS:3"),
       "NUM_STREAMS is 3 but STREAM_TYPE names 2"},
      {replaced(good, "STREAM_TYPE:MCP,LF0", "STREAM_TYPE:MCP,MCP"), "bad or repeated name"},
      {replaced(good, "FRAME_PERIOD:80\n", ""), "v.htsvoice: FRAME_PERIOD: missing"},
      {replaced(good, "COMMENT:", "COLOUR:"), "unknown key COLOUR"},
      {replaced(good, "IS_MSD[LF0]:1", "IS_MSD[LF0]:2"), "IS_MSD[LF0]: expected 0 or 1"},
      {replaced(good, "IS_MSD[LF0]:1", "IS_MSD[BAP]:1"), "IS_MSD[BAP]: unknown stream"},
      {replaced(good, "USE_GV[MCP]:1", "USE_GV[MCP]:0"), "GV_PDF[MCP]: given but USE_GV[MCP] is 0"},
      {replaced(good, range, "DURATION_PDF:0-x"), "[POSITION] DURATION_PDF: bad range \"0-x\""},
      {replaced(good, range, "DURATION_PDF:9-3"), "bad range"},
      {replaced(good, range, "DURATION_PDF:0-99999"), "ends past the"},
      {replaced(good, range + "\n", ""), "v.htsvoice: [POSITION] DURATION_PDF: missing"},
      {replaced(good, "GV_TREE[MCP]", "GV_TREES[MCP]"), "GV_TREES[MCP]: unknown"},
      {replaced(good, "NUM_WINDOWS[MCP]:3", "NUM_WINDOWS[MCP]:2"), "more ranges than NUM_WINDOWS"},
      {replaced(good, "NUM_WINDOWS[MCP]:3", "NUM_WINDOWS[MCP]:4"), "fewer ranges than NUM_WINDOWS"},
  };
  for (const auto& [bytes, message] : cases) EXPECT_THAT(parse_error(bytes), HasSubstr(message));
}

TEST(HtsVoice, RejectsBrokenData) {
  const std::string good = format_htsvoice(synthetic_voice());
  const std::size_t data = good.find("[DATA]\n") + 7;
  std::string count = good, nan = good, huge = good;
  count[data] = 4;  // 4 PDFs claimed, 3 stored
  huge[data + 3] = 0x7f;
  const float not_a_number = std::nanf("");
  std::memcpy(&nan[data + 8], &not_a_number, 4);
  std::string zero = good;
  zero[data] = 0;
  const std::pair<std::string, std::string> cases[] = {
      {count, "byte " + std::to_string(data) + ": DURATION_PDF: 4 PDFs of 24 bytes do not fit"},
      {huge, "do not fit in the section"},
      {zero, "DURATION_PDF: tree 1 has no PDF"},
      {nan, "byte " + std::to_string(data + 8) + ": DURATION_PDF: PDF value not finite"},
      {replaced(good, "3 -0.5 0 0.5", "3 -0.5 0 0.x"), "STREAM_WIN[MCP]: bad coefficient 0.x"},
      {replaced(good, "3 -0.5 0 0.5", "4 -0.5 0 0.5"), "a coefficient count and that many"},
      {replaced(good, "QS \"C-a\"", "QZ \"C-a\""), "DURATION_TREE: expected QS or a tree header"},
      {replaced(good, "{ \"*-a+*\" }", "{ \"*-a+*\" ]"), "expected , or } in question"},
      {replaced(good, "0 \"C-a\" -1", "0 \"C-x\" -1"), "DURATION_TREE: unknown question C-x"},
      {replaced(good, "0 \"C-a\" -1", "0 \"C-a\" -2"), "node -1 is not referenced"},
      {replaced(good, "0 \"C-a\" -1", "0 \"C-a\" 0"), "node 0 is not a new node index"},
      {replaced(good, "\"dur_s2_1\"", "\"dur_s2_4\""), "DURATION: leaf PDF 4 of 3"},
      {replaced(good, "\"dur_s2_1\"", "\"dur\""), "leaf dur has no PDF number"},
      {replaced(good, "{*}[4]", "{*}[3]"), "STREAM[MCP]: no tree for state 4"},
      {replaced(good, "{*}[4]", "{*}[x]"), "bad tree header {*}[x]"},
      {replaced(good, "{*}[2]", "{*}[3]"), "DURATION: tree for state 3"},
      {replaced(good, "\"C-a\" { \"*-a+*\" }", "\"C-a\" { \"*-a+*\" }\nQS \"C-a\" { x }"),
       "question C-a twice"},
  };
  for (const auto& [bytes, message] : cases) EXPECT_THAT(parse_error(bytes), HasSubstr(message));
}

TEST(HtsVoice, RefusesToWriteVoicesHtsEngineCouldNotLoad) {
  const auto rejects = [](const std::function<void(HtsVoice&)>& change, const std::string& what) {
    HtsVoice v = synthetic_voice();
    change(v);
    try {
      format_htsvoice(v);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  rejects([](HtsVoice& v) { v.streams[0].model.pdfs[1][0].mean.pop_back(); }, "expected 6");
  rejects([](HtsVoice& v) { v.streams[0].model.pdfs[1][0].msd_weight = 0.5f; }, "MSD weight");
  rejects([](HtsVoice& v) { v.duration.trees[0].nodes[0].no.value = 0; }, "not a later node");
  rejects([](HtsVoice& v) { v.duration.trees[0].nodes[1].question = 2; }, "out of range");
  rejects([](HtsVoice& v) { v.duration.questions[0].name = "a b"; }, "not plain");
  rejects([](HtsVoice& v) { v.duration.questions[1].patterns = {}; }, "has no pattern");
  rejects([](HtsVoice& v) { v.streams[1].model.trees.pop_back(); }, "PDF groups for 2 trees");
  rejects([](HtsVoice& v) { v.streams[1].name = "MCP"; }, "repeated");
  rejects([](HtsVoice& v) { v.streams[0].windows[1] = {}; }, "empty or non-finite window");
  rejects([](HtsVoice& v) { v.comment = "two\nlines"; }, "line break");
  rejects([](HtsVoice& v) { v.streams[1].gv = v.streams[0].gv; }, "use_gv off");
}

TEST(HtsVoice, WritesAtomically) {
  const ScratchDir dir("htsvoice");
  const std::filesystem::path path = dir / "voice.htsvoice";
  write_htsvoice(path, synthetic_voice());
  EXPECT_EQ(read_htsvoice(path), synthetic_voice());
  HtsVoice broken = synthetic_voice();
  broken.streams.clear();
  EXPECT_THROW(write_htsvoice(path, broken), Error);
  EXPECT_EQ(read_htsvoice(path), synthetic_voice());
}

TEST(HtsVoice, ReadsTheSltVoice) {
  if (oracle_missing(missing_files({kSlt}))) return;
  const HtsVoice v = read_htsvoice(kSlt);
  EXPECT_EQ(v.sampling_frequency, 32000);
  EXPECT_EQ(v.frame_period, 160);
  EXPECT_EQ(v.num_states, 5);
  EXPECT_EQ(v.gv_off_context, (std::vector<std::string>{"*-pau+*", "*-h#+*", "*-brth+*"}));
  ASSERT_EQ(v.duration.trees.size(), 1u);
  EXPECT_EQ(v.duration.pdfs[0].size(), 1029u);  // (41164 - 4) / (10 x 4) bytes
  EXPECT_GT(v.duration.questions.size(), 100u);
  ASSERT_EQ(v.streams.size(), 2u);
  EXPECT_EQ(v.streams[0].name, "MCP");
  EXPECT_EQ(v.streams[0].vector_length, 45);
  EXPECT_EQ(v.streams[0].option, "ALPHA=0.45");
  EXPECT_TRUE(v.streams[1].is_msd);
  EXPECT_EQ(v.streams[1].windows,
            (std::vector<std::vector<double>>{{1}, {-0.5, 0, 0.5}, {1, -2, 1}}));
  std::size_t pdf_bytes[2] = {1020188 - 163729 + 1, 1123332 - 1020189 + 1};
  for (int s = 0; s < 2; ++s) {
    const HtsStream& stream = v.streams[s];
    ASSERT_EQ(stream.model.trees.size(), 5u);
    std::size_t pdfs = 0, leaves = 0;
    for (std::size_t t = 0; t < 5; ++t) {
      EXPECT_EQ(stream.model.trees[t].state, static_cast<int>(t) + 2);
      pdfs += stream.model.pdfs[t].size();
      leaves += stream.model.trees[t].nodes.size() + 1;  // a binary tree: one leaf more than nodes
      EXPECT_EQ(stream.model.trees[t].nodes.size() + 1, stream.model.pdfs[t].size());
    }
    const std::size_t floats = 2 * stream.vector_length * 3 + (stream.is_msd ? 1 : 0);
    EXPECT_EQ(5 * 4 + pdfs * floats * 4, pdf_bytes[s]);
    EXPECT_EQ(leaves, pdfs);
    EXPECT_TRUE(stream.use_gv);
    EXPECT_EQ(stream.gv.pdfs.size(), 1u);
  }
  EXPECT_EQ(parse_htsvoice(format_htsvoice(v), "slt-again.htsvoice"), v);
}

}  // namespace
}  // namespace lasyn
