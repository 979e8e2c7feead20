#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

// HTS voice files (.htsvoice), the single-file voices of hts_engine API 1.10: what lasyn writes
// after training HSMMs, and what it reads back (its own voices and real ones).
//
// Layout. A text head of `KEY:value` lines in four sections, then a byte blob:
//   [GLOBAL]   HTS_VOICE_VERSION, SAMPLING_FREQUENCY (Hz), FRAME_PERIOD (samples), NUM_STATES
//              (emitting states per model, numbered 2..NUM_STATES+1 as in HTK), NUM_STREAMS,
//              STREAM_TYPE (comma-separated stream names, e.g. MCP,LF0), FULLCONTEXT_FORMAT,
//              FULLCONTEXT_VERSION, GV_OFF_CONTEXT (quoted patterns, comma-separated), COMMENT
//   [STREAM]   VECTOR_LENGTH[S], IS_MSD[S], NUM_WINDOWS[S], USE_GV[S], OPTION[S] per stream S
//   [POSITION] inclusive byte ranges "first-last" into the blob (offset 0 is the byte after the
//              "[DATA]\n" line): DURATION_PDF, DURATION_TREE, STREAM_WIN[S] (one range per
//              window, comma-separated), STREAM_PDF[S], STREAM_TREE[S], GV_PDF[S], GV_TREE[S]
//   [DATA]
// Tree sections are text: question lines `QS name { "pattern","pattern" }`, then one block per
// tree, `{pattern,...}[state]` followed either by one leaf name or by `{` node lines `}`, each node
// line being `index question no-branch yes-branch` (the NO branch first, as HTK writes it).
// Internal node indices are integers (0 the root); a leaf is any other name, whose trailing digits
// give its 1-based PDF number. Windows are text too: a count then the coefficients ("3 -0.5 0
// 0.5"). PDF sections are little-endian binary: one uint32 PDF count per tree (in tree order), then
// for every tree its PDFs, each `mean[L] variance[L]` float32 with L = vector length x windows,
// plus one float32 MSD weight (probability of the continuous space, i.e. voiced) for MSD streams.
// The duration model has one tree (state 2) over vectors of NUM_STATES state durations in frames,
// one window, no MSD; a GV model has vectors of the stream's vector length, one window, no MSD.
//
// lasyn is stricter than hts_engine, which skips unknown keys, reads ranges past the end and trusts
// tree references; every such file is an error here, so that what parses also synthesises.

struct HtsQuestion {
  std::string name;
  std::vector<std::string> patterns;  // at least one; '*' and '?' are wildcards
  friend bool operator==(const HtsQuestion&, const HtsQuestion&) = default;
};

// Where a node's answer leads: another node of the same tree, or a leaf.
struct HtsBranch {
  bool leaf = true;
  // Leaf: 1-based PDF number within the tree's PDFs. Node: its position in HtsTree::nodes, always
  // after the parent's (files list nodes top-down), which also makes every tree acyclic.
  std::size_t value = 1;
  friend bool operator==(const HtsBranch&, const HtsBranch&) = default;
};

struct HtsNode {
  std::size_t question = 0;  // index into HtsModel::questions
  HtsBranch no, yes;
  friend bool operator==(const HtsNode&, const HtsNode&) = default;
};

struct HtsTree {
  int state = 2;                      // 2..NUM_STATES+1; duration and GV trees use 2
  std::vector<std::string> patterns;  // contexts the tree serves; empty or {"*"}: all
  std::vector<HtsNode> nodes;         // nodes[0] is the root; empty: the tree is one leaf
  std::size_t single_leaf = 1;        // the PDF number when `nodes` is empty
  friend bool operator==(const HtsTree&, const HtsTree&) = default;
};

struct HtsPdf {
  std::vector<float> mean, variance;  // L values each
  float msd_weight = 1.0f;            // MSD streams only; 1 elsewhere (not stored in the file)
  friend bool operator==(const HtsPdf&, const HtsPdf&) = default;
};

// A decision-tree-clustered model: the duration model, one stream, or one stream's GV.
struct HtsModel {
  std::vector<HtsQuestion> questions;     // names unique
  std::vector<HtsTree> trees;             // empty: no tree section, every context uses pdfs[0][0]
  std::vector<std::vector<HtsPdf>> pdfs;  // per tree (one group when `trees` is empty)
  friend bool operator==(const HtsModel&, const HtsModel&) = default;
};

struct HtsStream {
  std::string name;  // as in STREAM_TYPE
  int vector_length = 0;
  bool is_msd = false;
  std::vector<std::vector<double>> windows;  // coefficients, centre at size / 2
  std::string option;                        // OPTION[S], e.g. "ALPHA=0.42"
  HtsModel model;                            // one tree per state at least
  bool use_gv = false;
  HtsModel gv;  // used only when use_gv
  friend bool operator==(const HtsStream&, const HtsStream&) = default;
};

struct HtsVoice {
  std::string version = "1.0";
  int sampling_frequency = 48000;
  int frame_period = 240;  // samples
  int num_states = 5;
  std::string fullcontext_format, fullcontext_version;
  std::vector<std::string> gv_off_context;  // label patterns whose states do not use GV
  std::string comment;
  HtsModel duration;
  std::vector<HtsStream> streams;
  friend bool operator==(const HtsVoice&, const HtsVoice&) = default;
};

// Errors name the file and the place: "FILE:LINE: ..." for the text head, "FILE: [POSITION]
// STREAM_PDF[LF0]: ..." for a missing or impossible range, "FILE: byte N: STREAM_TREE[MCP]: ..."
// (N counted from the start of the file) for the blob. Counts read from the blob are checked
// against its size before anything is allocated. Rejects NaN and infinite PDF values.
HtsVoice parse_htsvoice(std::string_view bytes, const std::string& file);
HtsVoice read_htsvoice(const std::filesystem::path& path);

// Bytes that parse_htsvoice reads back to an equal voice (leaf names are not kept: lasyn names
// leaves "<model>_s<state>_<pdf>"). Throws Error for a voice that hts_engine could not load or
// that parse_htsvoice would reject (sizes that disagree with the stream, dangling tree references,
// a stream state without a tree, names with spaces, quotes or commas, ...).
std::string format_htsvoice(const HtsVoice& voice);
void write_htsvoice(const std::filesystem::path& path, const HtsVoice& voice);  // atomic

// HTS context pattern matching, as hts_engine does it: '*' matches any run of characters (also
// none), '?' exactly one, everything else itself; the whole label must match.
bool hts_pattern_match(std::string_view label, std::string_view pattern);
bool hts_question_match(const HtsQuestion& question, std::string_view label);

// The PDF hts_engine uses for `label` (a full-context label name) in `state`: the first tree of
// that state whose patterns match the label, walked from its root. 0-based indices into
// model.pdfs. Throws Error when no tree serves the state and label.
struct HtsPdfRef {
  std::size_t tree = 0, pdf = 0;
  friend bool operator==(const HtsPdfRef&, const HtsPdfRef&) = default;
};
HtsPdfRef find_hts_pdf(const HtsModel& model, int state, std::string_view label);
const HtsPdf& hts_pdf(const HtsModel& model, int state, std::string_view label);

}  // namespace lasyn
