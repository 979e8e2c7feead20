#include "formats/htsvoice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>

#include "core/error.hpp"
#include "core/files.hpp"

namespace lasyn {
namespace {

// hts_engine reads head lines and tokens into 1024-byte buffers without bounds checks; keeping
// well inside them means a file that parses here cannot overflow hts_engine.
constexpr std::size_t kMaxText = 1000;
// Bounds on head numbers; they keep products of counts far from overflow.
constexpr long kMaxDimension = 1 << 16;
constexpr long kMaxInt = 0x7fffffff;
constexpr std::string_view kDataLine = "[DATA]";

// ---------------------------------------------------------------------------------------------
// Names, patterns and numbers

// Names and patterns must survive hts_engine's tokenizer, which splits at spaces and line breaks,
// treats quotes and a leading comma specially, and (in question lists) commas as separators.
bool plain(std::string_view s) {
  if (s.empty() || s.size() > kMaxText) return false;
  return std::none_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u <= 0x20 || u == 0x7f || c == '"' || c == '\'' || c == ',';
  });
}

// Tree-header patterns sit inside "{...}[state]", so brackets and parentheses would be misread.
bool plain_header_pattern(std::string_view s) {
  return plain(s) && s.find_first_of("{}[]()") == std::string_view::npos;
}

std::optional<long> parse_integer(std::string_view s, long low, long high) {
  if (s.empty() || s.size() > 12) return std::nullopt;
  long value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() || value < low || value > high)
    return std::nullopt;
  return value;
}

std::string number_text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

// ---------------------------------------------------------------------------------------------
// Model structure, checked identically before writing and after reading

struct ModelShape {
  std::string where;   // "DURATION", "STREAM[MCP]", "GV[MCP]": used in messages
  std::size_t length;  // floats per mean (vector length x windows)
  bool msd;
  int num_states;
  bool per_state;  // stream models need a tree for every state; others only state 2
};

void check_questions(const std::vector<HtsQuestion>& questions, const std::string& where) {
  std::set<std::string_view> names;
  for (const HtsQuestion& q : questions) {
    if (!plain(q.name)) throw Error(where + ": question name \"" + q.name + "\" is not plain");
    if (!names.insert(q.name).second) throw Error(where + ": question " + q.name + " twice");
    if (q.patterns.empty()) throw Error(where + ": question " + q.name + " has no pattern");
    for (const std::string& p : q.patterns)
      if (!plain(p)) throw Error(where + ": question " + q.name + ": bad pattern \"" + p + "\"");
  }
}

void check_branch(const HtsBranch& b, std::size_t position, const HtsTree& tree, std::size_t pdfs,
                  std::vector<int>& references, const std::string& where) {
  if (b.leaf) {
    if (b.value < 1 || b.value > pdfs)
      throw Error(fmt::format("{}: leaf PDF {} of {}", where, b.value, pdfs));
    return;
  }
  if (b.value <= position || b.value >= tree.nodes.size())
    throw Error(
        fmt::format("{}: node {} points to node {} (not a later node)", where, position, b.value));
  ++references[b.value];
}

void check_tree(const HtsTree& tree, std::size_t questions, std::size_t pdfs,
                const ModelShape& shape, const std::string& where) {
  if (tree.state < 2 || tree.state > shape.num_states + 1 || (!shape.per_state && tree.state != 2))
    throw Error(fmt::format("{}: tree for state {}", where, tree.state));
  for (const std::string& p : tree.patterns)
    if (!plain_header_pattern(p)) throw Error(where + ": bad tree pattern \"" + p + "\"");
  std::vector<int> references(tree.nodes.size(), 0);
  if (tree.nodes.empty()) check_branch({true, tree.single_leaf}, 0, tree, pdfs, references, where);
  for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
    const HtsNode& node = tree.nodes[i];
    if (node.question >= questions) throw Error(where + ": node question out of range");
    check_branch(node.no, i, tree, pdfs, references, where);
    check_branch(node.yes, i, tree, pdfs, references, where);
  }
  for (std::size_t i = 1; i < references.size(); ++i)
    if (references[i] != 1)
      throw Error(
          fmt::format("{}: node {} is reached {} times, not once", where, i, references[i]));
}

void check_pdf(const HtsPdf& pdf, const ModelShape& shape) {
  if (pdf.mean.size() != shape.length || pdf.variance.size() != shape.length)
    throw Error(fmt::format("{}: PDF with {}/{} values, expected {}", shape.where, pdf.mean.size(),
                            pdf.variance.size(), shape.length));
  const auto finite = [](float v) { return std::isfinite(v); };
  if (!std::all_of(pdf.mean.begin(), pdf.mean.end(), finite) ||
      !std::all_of(pdf.variance.begin(), pdf.variance.end(), finite) ||
      !std::isfinite(pdf.msd_weight))
    throw Error(shape.where + ": PDF value not finite");
  if (!shape.msd && pdf.msd_weight != 1.0f)
    throw Error(shape.where + ": MSD weight on a stream without MSD");
}

void check_model(const HtsModel& m, const ModelShape& shape) {
  check_questions(m.questions, shape.where);
  const std::size_t groups = std::max<std::size_t>(1, m.trees.size());
  if (m.pdfs.size() != groups)
    throw Error(fmt::format("{}: {} PDF groups for {} trees", shape.where, m.pdfs.size(), groups));
  for (const auto& group : m.pdfs) {
    if (group.empty()) throw Error(shape.where + ": a tree without PDFs");
    for (const HtsPdf& pdf : group) check_pdf(pdf, shape);
  }
  for (std::size_t t = 0; t < m.trees.size(); ++t)
    check_tree(m.trees[t], m.questions.size(), m.pdfs[t].size(), shape, shape.where);
  if (m.trees.empty()) return;
  const int states = shape.per_state ? shape.num_states : 1;
  for (int s = 2; s < 2 + states; ++s)
    if (std::none_of(m.trees.begin(), m.trees.end(),
                     [s](const HtsTree& t) { return t.state == s; }))
      throw Error(fmt::format("{}: no tree for state {}", shape.where, s));
}

ModelShape duration_shape(const HtsVoice& v) {
  return {"DURATION", static_cast<std::size_t>(v.num_states), false, v.num_states, false};
}
ModelShape stream_shape(const HtsVoice& v, const HtsStream& s) {
  return {"STREAM[" + s.name + "]", static_cast<std::size_t>(s.vector_length) * s.windows.size(),
          s.is_msd, v.num_states, true};
}
ModelShape gv_shape(const HtsVoice& v, const HtsStream& s) {
  return {"GV[" + s.name + "]", static_cast<std::size_t>(s.vector_length), false, v.num_states,
          false};
}

void check_text_value(const std::string& value, const std::string& key) {
  if (value.size() > kMaxText || value.find('\n') != std::string::npos)
    throw Error(key + ": value too long or with a line break");
}

void check_voice(const HtsVoice& v) {
  if (v.sampling_frequency < 1 || v.frame_period < 1) throw Error("sampling or frame period < 1");
  if (v.num_states < 1 || v.num_states > kMaxDimension) throw Error("NUM_STATES out of range");
  if (v.streams.empty()) throw Error("no stream");
  for (const auto* value : {&v.version, &v.fullcontext_format, &v.fullcontext_version, &v.comment})
    check_text_value(*value, "[GLOBAL]");
  for (const std::string& p : v.gv_off_context)
    if (!plain(p)) throw Error("GV_OFF_CONTEXT: bad pattern \"" + p + "\"");
  check_model(v.duration, duration_shape(v));
  std::set<std::string_view> names;
  for (const HtsStream& s : v.streams) {
    if (!plain_header_pattern(s.name) || !names.insert(s.name).second)
      throw Error("stream name \"" + s.name + "\" not plain or repeated");
    if (s.vector_length < 1 || s.vector_length > kMaxDimension)
      throw Error("VECTOR_LENGTH[" + s.name + "] out of range");
    if (s.windows.empty() || s.windows.size() > kMaxDimension)
      throw Error("NUM_WINDOWS[" + s.name + "] out of range");
    for (const auto& w : s.windows)
      if (w.empty() || !std::all_of(w.begin(), w.end(), [](double c) { return std::isfinite(c); }))
        throw Error("STREAM_WIN[" + s.name + "]: empty or non-finite window");
    check_text_value(s.option, "OPTION[" + s.name + "]");
    check_model(s.model, stream_shape(v, s));
    if (s.use_gv)
      check_model(s.gv, gv_shape(v, s));
    else if (s.gv != HtsModel{})
      throw Error("GV[" + s.name + "]: model given with use_gv off");
  }
}

// ---------------------------------------------------------------------------------------------
// Writing

std::string in_quotes(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string branch_text(const HtsBranch& b, const std::string& leaf_prefix) {
  return b.leaf ? in_quotes(fmt::format("{}{}", leaf_prefix, b.value))
                : fmt::format("-{}", b.value);
}

std::string tree_text(const HtsModel& m, const std::string& prefix) {
  std::string out;
  for (const HtsQuestion& q : m.questions) {
    out += "QS " + in_quotes(q.name) + " {";
    for (std::size_t i = 0; i < q.patterns.size(); ++i)
      out += (i ? "," : " ") + in_quotes(q.patterns[i]);
    out += " }\n";
  }
  for (const HtsTree& t : m.trees) {
    out += "\n";
    if (!t.patterns.empty()) {
      out += "{";
      for (std::size_t i = 0; i < t.patterns.size(); ++i) out += (i ? "," : "") + t.patterns[i];
      out += "}";
    }
    out += fmt::format("[{}]\n", t.state);
    const std::string leaf = fmt::format("{}_s{}_", prefix, t.state);
    if (t.nodes.empty()) {
      out += branch_text({true, t.single_leaf}, leaf) + "\n";
      continue;
    }
    out += "{\n";
    for (std::size_t i = 0; i < t.nodes.size(); ++i) {
      const HtsNode& n = t.nodes[i];
      out += fmt::format("   {}{} {} {} {}\n", i ? "-" : "", i,
                         in_quotes(m.questions[n.question].name), branch_text(n.no, leaf),
                         branch_text(n.yes, leaf));
    }
    out += "}\n";
  }
  return out;
}

void append_u32(std::string& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>(value >> (8 * i) & 0xff));
}

std::string pdf_bytes(const HtsModel& m, bool msd) {
  std::string out;
  for (const auto& group : m.pdfs) append_u32(out, static_cast<std::uint32_t>(group.size()));
  for (const auto& group : m.pdfs)
    for (const HtsPdf& pdf : group) {
      for (float v : pdf.mean) append_u32(out, std::bit_cast<std::uint32_t>(v));
      for (float v : pdf.variance) append_u32(out, std::bit_cast<std::uint32_t>(v));
      if (msd) append_u32(out, std::bit_cast<std::uint32_t>(pdf.msd_weight));
    }
  return out;
}

std::string window_text(const std::vector<double>& w) {
  std::string out = fmt::format("{}", w.size());
  for (double c : w) {
    out += ' ';
    out += number_text(c);
  }
  out += '\n';
  return out;
}

class BlobWriter {
 public:
  // Appends `content` and returns its inclusive range.
  std::string add(const std::string& content) {
    const std::size_t first = blob_.size();
    blob_ += content;
    return fmt::format("{}-{}", first, blob_.size() - 1);
  }
  void line(const std::string& key, const std::string& content) {
    lines_ += key + ":" + add(content) + "\n";
  }
  void tree_line(const std::string& key, const HtsModel& m, const std::string& prefix) {
    if (!m.trees.empty() || !m.questions.empty()) line(key, tree_text(m, prefix));
  }
  void raw_line(const std::string& text) { lines_ += text + "\n"; }
  const std::string& lines() const { return lines_; }
  const std::string& blob() const { return blob_; }

 private:
  std::string lines_, blob_;
};

std::string position_section(const HtsVoice& v, std::string& blob) {
  BlobWriter w;
  w.line("DURATION_PDF", pdf_bytes(v.duration, false));
  w.tree_line("DURATION_TREE", v.duration, "dur");
  for (const HtsStream& s : v.streams) {
    std::string ranges;
    for (const auto& window : s.windows)
      ranges += (ranges.empty() ? "" : ",") + w.add(window_text(window));
    w.raw_line("STREAM_WIN[" + s.name + "]:" + ranges);
  }
  for (const HtsStream& s : v.streams)
    w.line("STREAM_PDF[" + s.name + "]", pdf_bytes(s.model, s.is_msd));
  for (const HtsStream& s : v.streams)
    w.tree_line("STREAM_TREE[" + s.name + "]", s.model, lower(s.name));
  for (const HtsStream& s : v.streams)
    if (s.use_gv) w.line("GV_PDF[" + s.name + "]", pdf_bytes(s.gv, false));
  for (const HtsStream& s : v.streams)
    if (s.use_gv) w.tree_line("GV_TREE[" + s.name + "]", s.gv, "gv_" + lower(s.name));
  blob = w.blob();
  return w.lines();
}

std::string global_section(const HtsVoice& v) {
  std::string types, gv_off;
  for (const HtsStream& s : v.streams) types += (types.empty() ? "" : ",") + s.name;
  for (const std::string& p : v.gv_off_context)
    gv_off += (gv_off.empty() ? "" : ",") + in_quotes(p);
  std::string out = fmt::format(
      "[GLOBAL]\nHTS_VOICE_VERSION:{}\nSAMPLING_FREQUENCY:{}\nFRAME_PERIOD:{}\nNUM_STATES:{}"
      "\nNUM_STREAMS:{}\nSTREAM_TYPE:{}\nFULLCONTEXT_FORMAT:{}\nFULLCONTEXT_VERSION:{}\n",
      v.version, v.sampling_frequency, v.frame_period, v.num_states, v.streams.size(), types,
      v.fullcontext_format, v.fullcontext_version);
  if (!gv_off.empty()) out += "GV_OFF_CONTEXT:" + gv_off + "\n";
  return out + "COMMENT:" + v.comment + "\n";
}

std::string stream_section(const HtsVoice& v) {
  std::string out = "[STREAM]\n";
  const auto each = [&](const std::string& key, auto value) {
    for (const HtsStream& s : v.streams) out += key + "[" + s.name + "]:" + value(s) + "\n";
  };
  each("VECTOR_LENGTH", [](const HtsStream& s) { return fmt::format("{}", s.vector_length); });
  each("IS_MSD", [](const HtsStream& s) { return std::string(s.is_msd ? "1" : "0"); });
  each("NUM_WINDOWS", [](const HtsStream& s) { return fmt::format("{}", s.windows.size()); });
  each("USE_GV", [](const HtsStream& s) { return std::string(s.use_gv ? "1" : "0"); });
  each("OPTION", [](const HtsStream& s) { return s.option; });
  return out;
}

// ---------------------------------------------------------------------------------------------
// Reading: the text head

struct Range {
  std::size_t first = 0, size = 0;
};

struct Head {
  HtsVoice voice;
  std::map<std::string, std::string> positions;  // key (with [S]) -> range text
  std::size_t data_start = 0;                    // file offset of the blob
};

class HeadReader {
 public:
  HeadReader(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}

  Head read() {
    expect_section("[GLOBAL]");
    std::map<std::string, std::string> global = key_values("[STREAM]", false);
    read_global(global);
    read_streams(key_values("[POSITION]", true));
    head_.positions = key_values(std::string(kDataLine), true);
    head_.data_start = pos_;
    return std::move(head_);
  }

 private:
  std::optional<std::string_view> next_line() {
    while (pos_ < bytes_.size()) {
      const std::size_t end = std::min(bytes_.find('\n', pos_), bytes_.size());
      const std::string_view line = bytes_.substr(pos_, end - pos_);
      pos_ = std::min(end + 1, bytes_.size());
      ++line_;
      if (line.size() > kMaxText) throw Error(file_, line_, "line longer than 1000 bytes");
      if (!line.empty()) return line;
    }
    return std::nullopt;
  }

  void expect_section(std::string_view name) {
    const auto line = next_line();
    if (!line || *line != name)
      throw Error(file_, line_, "expected " + std::string(name) + " (not an HTS voice)");
  }

  // KEY:value lines until `end`; keys may carry a "[S]" stream name when `per_stream`.
  std::map<std::string, std::string> key_values(const std::string& end, bool per_stream) {
    std::map<std::string, std::string> values;
    while (true) {
      const auto line = next_line();
      if (!line) throw Error(file_, line_, "missing " + end + " line");
      if (*line == end) return values;
      const std::size_t colon = line->find(':');
      if (colon == std::string_view::npos) throw Error(file_, line_, "expected KEY:value");
      std::string key(line->substr(0, colon));
      if (per_stream && key.find('[') != std::string::npos) check_stream_key(key);
      if (!values.emplace(key, line->substr(colon + 1)).second)
        throw Error(file_, line_, key + " given twice");
      lines_of_[key] = line_;
    }
  }

  void check_stream_key(const std::string& key) {
    const std::size_t open = key.find('[');
    const std::string name = key.substr(open + 1, key.size() - open - 2);
    if (key.back() != ']' || !names_.count(name))
      throw Error(file_, line_, key + ": unknown stream");
  }

  std::size_t line_of(const std::string& key) const {
    const auto it = lines_of_.find(key);
    return it == lines_of_.end() ? line_ : it->second;
  }

  std::string take(std::map<std::string, std::string>& values, const std::string& key,
                   bool required) {
    const auto it = values.find(key);
    if (it == values.end()) {
      if (required) throw Error(file_, key + ": missing");
      return "";
    }
    std::string value = it->second;
    values.erase(it);
    return value;
  }

  long take_integer(std::map<std::string, std::string>& values, const std::string& key, long high) {
    const std::string text = take(values, key, true);
    const auto value = parse_integer(text, 1, high);
    if (!value) throw Error(file_, line_of(key), key + ": bad number \"" + text + "\"");
    return *value;
  }

  bool take_flag(std::map<std::string, std::string>& values, const std::string& key) {
    const std::string text = take(values, key, false);
    if (text != "" && text != "0" && text != "1")
      throw Error(file_, line_of(key), key + ": expected 0 or 1");
    return text == "1";
  }

  void reject_rest(const std::map<std::string, std::string>& values) {
    if (!values.empty())
      throw Error(file_, line_of(values.begin()->first), "unknown key " + values.begin()->first);
  }

  void read_global(std::map<std::string, std::string>& g) {
    HtsVoice& v = head_.voice;
    v.version = take(g, "HTS_VOICE_VERSION", false);
    v.sampling_frequency = static_cast<int>(take_integer(g, "SAMPLING_FREQUENCY", kMaxInt));
    v.frame_period = static_cast<int>(take_integer(g, "FRAME_PERIOD", kMaxInt));
    v.num_states = static_cast<int>(take_integer(g, "NUM_STATES", kMaxDimension));
    const long streams = take_integer(g, "NUM_STREAMS", kMaxDimension);
    const std::string types = take(g, "STREAM_TYPE", true);
    v.fullcontext_format = take(g, "FULLCONTEXT_FORMAT", false);
    v.fullcontext_version = take(g, "FULLCONTEXT_VERSION", false);
    v.gv_off_context = split_gv_off(take(g, "GV_OFF_CONTEXT", false));
    v.comment = take(g, "COMMENT", false);
    reject_rest(g);
    std::size_t start = 0;
    while (start <= types.size()) {
      const std::size_t comma = std::min(types.find(',', start), types.size());
      HtsStream s;
      s.name = types.substr(start, comma - start);
      if (!plain_header_pattern(s.name) || !names_.insert(s.name).second)
        throw Error(file_, line_of("STREAM_TYPE"), "STREAM_TYPE: bad or repeated name");
      v.streams.push_back(std::move(s));
      start = comma + 1;
    }
    if (static_cast<long>(v.streams.size()) != streams)
      throw Error(
          file_, line_of("NUM_STREAMS"),
          fmt::format("NUM_STREAMS is {} but STREAM_TYPE names {}", streams, v.streams.size()));
  }

  std::vector<std::string> split_gv_off(const std::string& text) {
    std::vector<std::string> patterns;
    std::size_t i = 0;
    while (i < text.size()) {
      if (!patterns.empty()) {
        if (text[i] != ',') break;
        ++i;
      }
      const std::size_t close =
          i < text.size() && text[i] == '"' ? text.find('"', i + 1) : std::string::npos;
      if (close == std::string::npos) break;
      patterns.push_back(text.substr(i + 1, close - i - 1));
      if (!plain(patterns.back())) break;
      i = close + 1;
    }
    if (i != text.size())
      throw Error(file_, line_of("GV_OFF_CONTEXT"), "GV_OFF_CONTEXT: expected \"pattern\",...");
    return patterns;
  }

  void read_streams(std::map<std::string, std::string> values) {
    for (HtsStream& s : head_.voice.streams) {
      const std::string tag = "[" + s.name + "]";
      s.vector_length =
          static_cast<int>(take_integer(values, "VECTOR_LENGTH" + tag, kMaxDimension));
      s.is_msd = take_flag(values, "IS_MSD" + tag);
      const long windows = take_integer(values, "NUM_WINDOWS" + tag, kMaxDimension);
      s.windows.resize(static_cast<std::size_t>(windows));
      s.use_gv = take_flag(values, "USE_GV" + tag);
      s.option = take(values, "OPTION" + tag, false);
    }
    reject_rest(values);
  }

  std::string_view bytes_;
  const std::string& file_;
  std::size_t pos_ = 0, line_ = 0;
  Head head_;
  std::set<std::string> names_;
  std::map<std::string, std::size_t> lines_of_;
};

// ---------------------------------------------------------------------------------------------
// Reading: the blob

// One section of the blob, with errors that name its key and the absolute byte offset.
struct Section {
  std::string_view bytes;
  std::size_t file_offset;
  std::string key;
  const std::string* file;

  Error error(std::size_t offset, const std::string& message) const {
    return Error::at_byte(*file, file_offset + offset, key + ": " + message);
  }
};

// hts_engine's pattern tokenizer: space and line break separate, a token may be quoted with ' or
// ", and a comma at the start of a token is a token of its own.
class PatternTokens {
 public:
  explicit PatternTokens(const Section& s) : s_(s) {}

  bool next(std::string& token) {
    const std::string_view b = s_.bytes;
    while (pos_ < b.size() && (b[pos_] == ' ' || b[pos_] == '\n')) ++pos_;
    if (pos_ >= b.size()) return false;
    start_ = pos_;
    const char c = b[pos_];
    if (c == '"' || c == '\'') {
      const std::size_t close = b.find(c, pos_ + 1);
      if (close == std::string_view::npos) throw s_.error(start_, "unterminated quote");
      token = b.substr(pos_ + 1, close - pos_ - 1);
      pos_ = close + 1;
    } else if (c == ',') {
      token = ",";
      ++pos_;
    } else {
      const std::size_t end = std::min(b.find_first_of(" \n", pos_), b.size());
      token = b.substr(pos_, end - pos_);
      pos_ = end;
    }
    if (token.size() > kMaxText) throw s_.error(start_, "token longer than 1000 bytes");
    return true;
  }

  std::string expect(const std::string& what) {
    std::string token;
    if (!next(token)) throw s_.error(s_.bytes.size(), "ends where " + what + " was expected");
    return token;
  }

  std::size_t start() const { return start_; }

 private:
  const Section& s_;
  std::size_t pos_ = 0, start_ = 0;
};

bool is_node_index(std::string_view t) {
  return std::all_of(t.begin(), t.end(), [](char c) { return (c >= '0' && c <= '9') || c == '-'; });
}

// A leaf's PDF number: the trailing digits of its name, as hts_engine takes them.
std::optional<std::size_t> leaf_number(std::string_view name) {
  std::size_t i = name.size();
  while (i > 0 && name[i - 1] >= '0' && name[i - 1] <= '9') --i;
  const auto value = parse_integer(name.substr(i), 1, kMaxInt);
  if (!value) return std::nullopt;
  return static_cast<std::size_t>(*value);
}

class TreeReader {
 public:
  explicit TreeReader(const Section& s) : s_(s), tokens_(s) {}

  void read(HtsModel& m) {
    std::string token;
    while (tokens_.next(token)) {
      if (token == "QS") {
        read_question(m);
      } else if (token.find('[') != std::string::npos) {
        HtsTree tree = read_header(token);
        read_body(tree);
        m.trees.push_back(std::move(tree));
      } else {
        throw s_.error(tokens_.start(), "expected QS or a tree header, found \"" + token + "\"");
      }
    }
  }

 private:
  std::string plain_token(const std::string& what) {
    std::string token = tokens_.expect(what);
    if (!plain(token)) throw s_.error(tokens_.start(), "bad " + what + " \"" + token + "\"");
    return token;
  }

  void read_question(HtsModel& m) {
    HtsQuestion q;
    q.name = plain_token("question name");
    if (questions_.count(q.name)) throw s_.error(tokens_.start(), "question " + q.name + " twice");
    if (tokens_.expect("{") != "{") throw s_.error(tokens_.start(), "expected { after QS name");
    while (true) {
      q.patterns.push_back(plain_token("pattern"));
      const std::string separator = tokens_.expect("} or ,");
      if (separator == "}") break;
      if (separator != ",") throw s_.error(tokens_.start(), "expected , or } in question");
    }
    questions_[q.name] = m.questions.size();
    m.questions.push_back(std::move(q));
  }

  HtsTree read_header(const std::string& token) {
    HtsTree tree;
    std::string_view rest = token;
    if (rest.front() == '{') {
      const std::size_t close = rest.rfind('}');
      std::string_view inner = rest.substr(1, close == std::string_view::npos ? 0 : close - 1);
      if (close == std::string_view::npos) throw s_.error(tokens_.start(), "tree header without }");
      if (inner.size() >= 2 && inner.front() == '(' && inner.back() == ')')
        inner = inner.substr(1, inner.size() - 2);
      std::size_t start = 0;
      while (start <= inner.size()) {
        const std::size_t comma = std::min(inner.find(',', start), inner.size());
        tree.patterns.emplace_back(inner.substr(start, comma - start));
        if (!plain_header_pattern(tree.patterns.back()))
          throw s_.error(tokens_.start(), "bad tree pattern in " + token);
        start = comma + 1;
      }
      rest = rest.substr(close + 1);
    }
    const auto state = rest.size() >= 3 && rest.front() == '[' && rest.back() == ']'
                           ? parse_integer(rest.substr(1, rest.size() - 2), 2, kMaxDimension + 1)
                           : std::nullopt;
    if (!state) throw s_.error(tokens_.start(), "bad tree header " + token);
    tree.state = static_cast<int>(*state);
    return tree;
  }

  HtsBranch branch(const std::string& token, std::set<long>& pending) {
    if (!is_node_index(token)) {
      const auto number = leaf_number(token);
      if (!number) throw s_.error(tokens_.start(), "leaf " + token + " has no PDF number");
      return {true, *number};
    }
    const auto index = parse_integer(token, -kMaxInt, kMaxInt);
    if (!index || *index == 0 || pending.count(*index) || defined_.count(*index))
      throw s_.error(tokens_.start(), "node " + token + " is not a new node index");
    pending.insert(*index);
    return {false, static_cast<std::size_t>(*index + kMaxInt)};  // resolved after the block
  }

  void read_body(HtsTree& tree) {
    const std::string first = tokens_.expect("tree body");
    if (first != "{") {
      const auto number = leaf_number(first);
      if (!number || !plain(first)) throw s_.error(tokens_.start(), "bad leaf " + first);
      tree.single_leaf = *number;
      return;
    }
    defined_.clear();
    std::set<long> pending{0};
    std::map<long, std::size_t> position;  // node index -> line order
    while (true) {
      const std::string token = tokens_.expect("node or }");
      if (token == "}") break;
      const auto index = parse_integer(token, -kMaxInt, kMaxInt);
      if (!index || !pending.erase(*index))
        throw s_.error(tokens_.start(), "node " + token + " is not referenced by an earlier node");
      defined_.insert(*index);
      position[*index] = tree.nodes.size();
      HtsNode node;
      const std::string name = plain_token("question name");
      const auto q = questions_.find(name);
      if (q == questions_.end()) throw s_.error(tokens_.start(), "unknown question " + name);
      node.question = q->second;
      node.no = branch(tokens_.expect("no branch"), pending);
      node.yes = branch(tokens_.expect("yes branch"), pending);
      tree.nodes.push_back(node);
    }
    if (tree.nodes.empty() || !pending.empty())
      throw s_.error(tokens_.start(),
                     fmt::format("tree for state {} has undefined nodes", tree.state));
    for (HtsNode& node : tree.nodes)
      for (HtsBranch* b : {&node.no, &node.yes})
        if (!b->leaf) b->value = position.at(static_cast<long>(b->value) - kMaxInt);
  }

  const Section& s_;
  PatternTokens tokens_;
  std::map<std::string, std::size_t> questions_;
  std::set<long> defined_;
};

std::uint32_t load_u32(std::string_view bytes, std::size_t offset) {
  std::uint32_t value = 0;
  for (int i = 3; i >= 0; --i)
    value = value << 8 | static_cast<unsigned char>(bytes[offset + static_cast<std::size_t>(i)]);
  return value;
}

void read_pdfs(const Section& s, HtsModel& m, const ModelShape& shape) {
  const std::size_t groups = std::max<std::size_t>(1, m.trees.size());
  const std::size_t floats = 2 * shape.length + (shape.msd ? 1 : 0);
  if (s.bytes.size() < 4 * groups)
    throw s.error(0, fmt::format("{} PDF counts need {} bytes, the section has {}", groups,
                                 4 * groups, s.bytes.size()));
  std::size_t remaining = s.bytes.size() - 4 * groups;
  std::vector<std::size_t> counts(groups);
  for (std::size_t g = 0; g < groups; ++g) {
    counts[g] = load_u32(s.bytes, 4 * g);
    if (counts[g] == 0) throw s.error(4 * g, fmt::format("tree {} has no PDF", g + 1));
    if (counts[g] > remaining / (4 * floats))
      throw s.error(4 * g, fmt::format("{} PDFs of {} bytes do not fit in the section", counts[g],
                                       4 * floats));
    remaining -= counts[g] * 4 * floats;
  }
  if (remaining != 0) throw s.error(s.bytes.size() - remaining, "bytes after the last PDF");
  std::size_t offset = 4 * groups;
  const auto next = [&] {
    const float v = std::bit_cast<float>(load_u32(s.bytes, offset));
    if (!std::isfinite(v)) throw s.error(offset, "PDF value not finite");
    offset += 4;
    return v;
  };
  m.pdfs.assign(groups, {});
  for (std::size_t g = 0; g < groups; ++g)
    for (std::size_t k = 0; k < counts[g]; ++k) {
      HtsPdf pdf;
      pdf.mean.resize(shape.length);
      pdf.variance.resize(shape.length);
      for (float& v : pdf.mean) v = next();
      for (float& v : pdf.variance) v = next();
      if (shape.msd) pdf.msd_weight = next();
      m.pdfs[g].push_back(std::move(pdf));
    }
}

std::vector<double> read_window(const Section& s) {
  std::vector<std::string_view> tokens;
  std::size_t pos = 0;
  while (true) {
    pos = s.bytes.find_first_not_of(" \t\n", pos);
    if (pos == std::string_view::npos) break;
    const std::size_t end = std::min(s.bytes.find_first_of(" \t\n", pos), s.bytes.size());
    tokens.push_back(s.bytes.substr(pos, end - pos));
    pos = end;
  }
  const auto count = tokens.empty() ? std::nullopt : parse_integer(tokens[0], 1, kMaxInt);
  if (!count || static_cast<std::size_t>(*count) + 1 != tokens.size())
    throw s.error(0, "expected a coefficient count and that many coefficients");
  std::vector<double> window;
  for (std::size_t i = 1; i < tokens.size(); ++i) {
    double c = 0;
    const auto [end, ec] =
        std::from_chars(tokens[i].data(), tokens[i].data() + tokens[i].size(), c);
    if (ec != std::errc() || end != tokens[i].data() + tokens[i].size() || !std::isfinite(c))
      throw s.error(static_cast<std::size_t>(tokens[i].data() - s.bytes.data()),
                    "bad coefficient " + std::string(tokens[i]));
    window.push_back(c);
  }
  return window;
}

class BlobReader {
 public:
  BlobReader(Head& head, std::string_view bytes, const std::string& file)
      : head_(head), blob_(bytes.substr(head.data_start)), file_(file) {}

  HtsVoice read() {
    HtsVoice& v = head_.voice;
    read_model("DURATION_PDF", "DURATION_TREE", v.duration, duration_shape(v));
    for (HtsStream& s : v.streams) {
      const std::string tag = "[" + s.name + "]";
      read_windows("STREAM_WIN" + tag, s);
      read_model("STREAM_PDF" + tag, "STREAM_TREE" + tag, s.model, stream_shape(v, s));
      if (s.use_gv) {
        read_model("GV_PDF" + tag, "GV_TREE" + tag, s.gv, gv_shape(v, s));
      } else if (head_.positions.count("GV_PDF" + tag) || head_.positions.count("GV_TREE" + tag)) {
        throw Error(file_, "[POSITION] GV_PDF" + tag + ": given but USE_GV" + tag + " is 0");
      }
    }
    if (!head_.positions.empty())
      throw Error(file_, "[POSITION] " + head_.positions.begin()->first + ": unknown key");
    return std::move(v);
  }

 private:
  Range range(const std::string& key, std::string_view text) const {
    const std::size_t dash = text.find('-');
    const auto first = parse_integer(text.substr(0, dash), 0, kMaxInt);
    const auto last = dash == std::string_view::npos
                          ? std::nullopt
                          : parse_integer(text.substr(dash + 1), 0, kMaxInt);
    if (!first || !last || *first > *last)
      throw Error(file_, "[POSITION] " + key + ": bad range \"" + std::string(text) + "\"");
    if (static_cast<std::size_t>(*last) >= blob_.size())
      throw Error(file_, fmt::format("[POSITION] {}: range {} ends past the {}-byte data", key,
                                     text, blob_.size()));
    return {static_cast<std::size_t>(*first), static_cast<std::size_t>(*last - *first + 1)};
  }

  std::optional<Section> section(const std::string& key, bool required) {
    const auto it = head_.positions.find(key);
    if (it == head_.positions.end()) {
      if (required) throw Error(file_, "[POSITION] " + key + ": missing");
      return std::nullopt;
    }
    const Range r = range(key, it->second);
    head_.positions.erase(it);
    return Section{blob_.substr(r.first, r.size), head_.data_start + r.first, key, &file_};
  }

  void read_model(const std::string& pdf_key, const std::string& tree_key, HtsModel& m,
                  const ModelShape& shape) {
    if (const auto trees = section(tree_key, false)) TreeReader(*trees).read(m);
    read_pdfs(*section(pdf_key, true), m, shape);
    try {
      check_model(m, shape);
    } catch (const Error& e) {
      throw Error(file_, e.what());
    }
  }

  void read_windows(const std::string& key, HtsStream& s) {
    const auto it = head_.positions.find(key);
    if (it == head_.positions.end()) throw Error(file_, "[POSITION] " + key + ": missing");
    const std::string text = it->second;
    head_.positions.erase(it);
    std::size_t start = 0;
    for (std::size_t w = 0; w < s.windows.size(); ++w) {
      const std::size_t comma = std::min(text.find(',', start), text.size());
      if (start > text.size())
        throw Error(file_, "[POSITION] " + key + ": fewer ranges than NUM_WINDOWS");
      const Range r = range(key, std::string_view(text).substr(start, comma - start));
      s.windows[w] =
          read_window({blob_.substr(r.first, r.size), head_.data_start + r.first, key, &file_});
      start = comma + 1;
    }
    if (start <= text.size())
      throw Error(file_, "[POSITION] " + key + ": more ranges than NUM_WINDOWS");
  }

  Head& head_;
  std::string_view blob_;
  const std::string& file_;
};

}  // namespace

HtsVoice parse_htsvoice(std::string_view bytes, const std::string& file) {
  Head head = HeadReader(bytes, file).read();
  return BlobReader(head, bytes, file).read();
}

HtsVoice read_htsvoice(const std::filesystem::path& path) {
  return parse_htsvoice(read_file(path), path.string());
}

std::string format_htsvoice(const HtsVoice& voice) {
  check_voice(voice);
  std::string blob;
  const std::string positions = position_section(voice, blob);
  return global_section(voice) + stream_section(voice) + "[POSITION]\n" + positions + "[DATA]\n" +
         blob;
}

void write_htsvoice(const std::filesystem::path& path, const HtsVoice& voice) {
  write_file(path, format_htsvoice(voice));
}

bool hts_pattern_match(std::string_view label, std::string_view pattern) {
  std::size_t s = 0, p = 0, star = std::string_view::npos, resume = 0;
  while (s < label.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      resume = s;
    } else if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == label[s])) {
      ++s;
      ++p;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      s = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool hts_question_match(const HtsQuestion& question, std::string_view label) {
  return std::any_of(question.patterns.begin(), question.patterns.end(),
                     [label](const std::string& p) { return hts_pattern_match(label, p); });
}

HtsPdfRef find_hts_pdf(const HtsModel& model, int state, std::string_view label) {
  if (model.trees.empty()) return {0, 0};
  for (std::size_t t = 0; t < model.trees.size(); ++t) {
    const HtsTree& tree = model.trees[t];
    if (tree.state != state) continue;
    if (!tree.patterns.empty() &&
        std::none_of(tree.patterns.begin(), tree.patterns.end(),
                     [label](const std::string& p) { return hts_pattern_match(label, p); }))
      continue;
    if (tree.nodes.empty()) return {t, tree.single_leaf - 1};
    std::size_t position = 0;
    while (true) {
      const HtsNode& node = tree.nodes[position];
      const HtsBranch& next =
          hts_question_match(model.questions[node.question], label) ? node.yes : node.no;
      if (next.leaf) return {t, next.value - 1};
      position = next.value;
    }
  }
  throw Error(fmt::format("no tree for state {} serves label {}", state, label));
}

const HtsPdf& hts_pdf(const HtsModel& model, int state, std::string_view label) {
  const HtsPdfRef ref = find_hts_pdf(model, state, label);
  return model.pdfs[ref.tree][ref.pdf];
}

}  // namespace lasyn
