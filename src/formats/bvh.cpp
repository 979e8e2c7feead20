#include "formats/bvh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"

namespace lasyn {
namespace {

constexpr std::array<std::string_view, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};

std::optional<BvhChannel> parse_channel(std::string_view name) {
  for (std::size_t i = 0; i < kChannelNames.size(); ++i) {
    if (name == kChannelNames[i]) return static_cast<BvhChannel>(i);
  }
  return std::nullopt;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool is_brace(char c) { return c == '{' || c == '}'; }

// Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "'" + std::string.
std::string in_quotes(std::string_view token) {
  std::string out;
  out.reserve(token.size() + 2);
  out += '\'';
  out += token;
  out += '\'';
  return out;
}

std::string describe(std::string_view token) {
  return token.empty() ? std::string("the end of the file") : in_quotes(token);
}

// The HIERARCHY section and the MOTION header are free-form: tokens may be spread over lines at
// will, and braces are tokens of their own even when written against a name ("Hips{"). The frame
// lines are then read line by line from the same TextLines.
class Tokens {
 public:
  explicit Tokens(TextLines& lines) : lines_(lines) {}

  // The next token, or an empty view at the end of the text.
  std::string_view next() {
    std::string_view token = split_token();
    while (token.empty()) {
      const std::optional<std::string_view> line = lines_.next();
      if (!line) {
        token_line_ = std::max<std::size_t>(lines_.line_number(), 1);
        return {};
      }
      rest_ = *line;
      token = split_token();
    }
    token_line_ = lines_.line_number();
    return token;
  }

  // The line of the token last returned (the last line after the end of the text).
  std::size_t line() const { return token_line_; }
  std::string_view rest_of_line() const { return rest_; }
  TextLines& lines() { return lines_; }

  Error error(const std::string& message) const {
    return Error(lines_.file(), token_line_, message);
  }

 private:
  // Splits the next token off rest_: a lone brace, or a run of characters up to a blank or brace.
  std::string_view split_token() {
    std::size_t begin = 0;
    while (begin < rest_.size() && is_blank(rest_[begin])) ++begin;
    std::size_t end = begin;
    if (end < rest_.size() && is_brace(rest_[end])) {
      ++end;
    } else {
      while (end < rest_.size() && !is_blank(rest_[end]) && !is_brace(rest_[end])) ++end;
    }
    const std::string_view token = rest_.substr(begin, end - begin);
    rest_.remove_prefix(end);
    return token;
  }

  TextLines& lines_;
  std::string_view rest_;
  std::size_t token_line_ = 1;
};

double read_number(Tokens& tokens, const std::string& what) {
  const std::string_view token = tokens.next();
  const std::optional<double> value = parse_finite_double(token);
  if (!value) throw tokens.error("expected a number for " + what + ", found " + describe(token));
  return *value;
}

Eigen::Vector3d read_offset(Tokens& tokens, const std::string& owner) {
  Eigen::Vector3d offset;
  for (int i = 0; i < 3; ++i) offset[i] = read_number(tokens, "the OFFSET of " + owner);
  return offset;
}

std::vector<BvhChannel> read_channels(Tokens& tokens, const std::string& owner) {
  const std::string_view count_token = tokens.next();
  const std::optional<std::int64_t> count = parse_int64(count_token);
  if (!count || *count < 0 || *count > 6) {
    throw tokens.error("CHANNELS of " + owner + " needs a count from 0 to 6, found " +
                       describe(count_token));
  }
  std::vector<BvhChannel> channels;
  for (std::int64_t i = 0; i < *count; ++i) {
    const std::string_view name = tokens.next();
    const std::optional<BvhChannel> channel = parse_channel(name);
    if (!channel) throw tokens.error("unknown channel " + describe(name) + " in " + owner);
    if (std::find(channels.begin(), channels.end(), *channel) != channels.end()) {
      throw tokens.error("duplicate channel " + in_quotes(name) + " in " + owner);
    }
    channels.push_back(*channel);
  }
  return channels;
}

void expect_keyword(Tokens& tokens, std::string_view keyword, const std::string& context) {
  const std::string_view token = tokens.next();
  if (token != keyword) {
    throw tokens.error("expected " + in_quotes(keyword) + " " + context + ", found " +
                       describe(token));
  }
}

// Reads "HIERARCHY" and the joints up to and including the MOTION keyword. Nesting is tracked
// with an explicit stack rather than recursion, so that no file can exhaust the call stack.
class HierarchyParser {
 public:
  explicit HierarchyParser(Tokens& tokens) : tokens_(tokens) {}

  std::vector<BvhJoint> parse() {
    expect_header();
    while (true) {
      const std::string_view token = tokens_.next();
      if (!open_.empty()) {
        joint_item(token);
      } else if (token == "ROOT") {
        open_joint("ROOT", -1);
      } else if (token == "MOTION") {
        break;
      } else if (token.empty()) {
        throw tokens_.error("missing MOTION section");
      } else {
        throw tokens_.error("expected ROOT or MOTION, found " + in_quotes(token));
      }
    }
    if (joints_.empty()) throw tokens_.error("HIERARCHY has no ROOT");
    return std::move(joints_);
  }

 private:
  // A joint whose '{' has been read and whose '}' has not.
  struct OpenJoint {
    int index;
    std::size_t line;
    bool has_offset = false;
    bool has_channels = false;
  };

  void expect_header() {
    const std::string_view token = tokens_.next();
    if (token.empty()) throw tokens_.error("empty file");
    if (token != "HIERARCHY") throw tokens_.error("expected HIERARCHY, found " + in_quotes(token));
  }

  std::string owner() const { return "joint " + in_quotes(joints_[open_.back().index].name); }

  void joint_item(std::string_view token) {
    OpenJoint& top = open_.back();
    if (token == "OFFSET") {
      if (top.has_offset) throw tokens_.error("second OFFSET in " + owner());
      joints_[top.index].offset = read_offset(tokens_, owner());
      top.has_offset = true;
    } else if (token == "CHANNELS") {
      if (top.has_channels) throw tokens_.error("second CHANNELS in " + owner());
      joints_[top.index].channels = read_channels(tokens_, owner());
      top.has_channels = true;
    } else if (token == "JOINT") {
      open_joint("JOINT", top.index);
    } else if (token == "End") {
      end_site();
    } else if (token == "}") {
      close_joint();
    } else if (token.empty() || token == "MOTION") {
      throw tokens_.error(fmt::format("missing '}}' of {} opened at line {}", owner(), top.line));
    } else {
      throw tokens_.error("unknown keyword " + in_quotes(token) + " in " + owner());
    }
  }

  void open_joint(const std::string& keyword, int parent) {
    const std::size_t keyword_line = tokens_.line();
    const std::string_view name = tokens_.next();
    if (name.empty() || name == "{" || tokens_.line() != keyword_line) {
      throw Error(tokens_.lines().file(), keyword_line, keyword + " with no name");
    }
    if (name == "}") throw tokens_.error("unexpected '}' after " + keyword);
    const auto [first, inserted] = name_lines_.emplace(std::string(name), keyword_line);
    if (!inserted) {
      throw tokens_.error(fmt::format("duplicate joint name {} (first at line {})", in_quotes(name),
                                      first->second));
    }
    expect_keyword(tokens_, "{", "after " + keyword + " " + in_quotes(name));
    BvhJoint joint;
    joint.name = std::string(name);
    joint.parent = parent;
    joints_.push_back(std::move(joint));
    open_.push_back({static_cast<int>(joints_.size() - 1), keyword_line});
  }

  void end_site() {
    expect_keyword(tokens_, "Site", "after 'End'");
    const std::size_t site_line = tokens_.line();
    BvhJoint& joint = joints_[open_.back().index];
    if (joint.end_site) throw tokens_.error("second End Site in " + owner());
    const std::string site = "the End Site of " + owner();
    expect_keyword(tokens_, "{", "after End Site");
    std::optional<Eigen::Vector3d> offset;
    while (true) {
      const std::string_view token = tokens_.next();
      if (token == "}") break;
      if (token == "OFFSET" && !offset) {
        offset = read_offset(tokens_, site);
      } else if (token == "OFFSET") {
        throw tokens_.error("second OFFSET in " + site);
      } else if (token.empty()) {
        throw tokens_.error(fmt::format("missing '}}' of {} opened at line {}", site, site_line));
      } else {
        throw tokens_.error("unknown keyword " + in_quotes(token) + " in " + site);
      }
    }
    if (!offset) throw tokens_.error(site + " has no OFFSET");
    joint.end_site = *offset;
  }

  void close_joint() {
    if (!open_.back().has_offset) throw tokens_.error(owner() + " has no OFFSET");
    open_.pop_back();
  }

  Tokens& tokens_;
  std::vector<BvhJoint> joints_;
  std::vector<OpenJoint> open_;
  std::unordered_map<std::string, std::size_t> name_lines_;
};

// Frame values follow each other in joint order, each joint's in its channel order.
void assign_channel_columns(std::vector<BvhJoint>& joints) {
  std::size_t column = 0;
  for (BvhJoint& joint : joints) {
    joint.first_channel = column;
    column += joint.channels.size();
  }
}

// The value after "Frames:" or "Frame Time:", which must share its line: otherwise a missing
// value would silently take the first number of the first frame.
std::string_view value_after(Tokens& tokens, const std::string& keyword) {
  const std::size_t keyword_line = tokens.line();
  const std::string_view token = tokens.next();
  if (token.empty() || tokens.line() != keyword_line) {
    throw Error(tokens.lines().file(), keyword_line, keyword + " has no value");
  }
  return token;
}

std::size_t read_frame_count(Tokens& tokens) {
  expect_keyword(tokens, "Frames:", "after MOTION");
  const std::string_view token = value_after(tokens, "Frames:");
  const std::optional<std::int64_t> count = parse_int64(token);
  if (!count) throw tokens.error("Frames: needs a whole number, found " + in_quotes(token));
  if (*count < 0) throw tokens.error("negative frame count " + std::string(token));
  return static_cast<std::size_t>(*count);
}

double read_frame_time(Tokens& tokens) {
  expect_keyword(tokens, "Frame", "after the frame count");
  expect_keyword(tokens, "Time:", "after 'Frame'");
  const std::string_view token = value_after(tokens, "Frame Time:");
  const std::optional<double> time = parse_finite_double(token);
  if (!time) throw tokens.error("Frame Time: needs a number, found " + in_quotes(token));
  if (*time <= 0) throw tokens.error("Frame Time must be positive, found " + in_quotes(token));
  std::string_view rest = tokens.rest_of_line();
  if (const std::string_view extra = next_token(rest); !extra.empty()) {
    throw tokens.error("unexpected " + in_quotes(extra) + " after the frame time");
  }
  return *time;
}

void read_motion_header(Tokens& tokens, Bvh& bvh) {
  bvh.frame_count = read_frame_count(tokens);
  bvh.frame_time = read_frame_time(tokens);
  if (bvh.frame_count > 0 && bvh.channel_count() == 0) {
    throw tokens.error(
        fmt::format("Frames: {} but the hierarchy has no channels", bvh.frame_count));
  }
}

// Appends the values of one frame line to `motion`; returns how many tokens the line holds, which
// differs from `expected` only on a malformed line (then `motion` is left partly extended).
std::size_t read_frame_line(std::string_view line, std::size_t expected,
                            std::vector<double>& motion, const TextLines& lines) {
  const char* p = line.data();
  const char* const end = p + line.size();
  std::size_t found = 0;
  while (true) {
    while (p != end && is_blank(*p)) ++p;
    if (p == end) return found;
    const char* const start = p;
    while (p != end && !is_blank(*p)) ++p;
    if (found < expected) {
      const std::string_view token(start, static_cast<std::size_t>(p - start));
      const std::optional<double> value = parse_finite_double(token);
      if (!value) {
        throw lines.error(
            fmt::format("invalid channel value {} (column {})", in_quotes(token), found + 1));
      }
      motion.push_back(*value);
    }
    ++found;
  }
}

bool is_blank_line(std::string_view line) {
  return std::all_of(line.begin(), line.end(), is_blank);
}

void read_frames(TextLines& lines, std::size_t remaining_bytes, Bvh& bvh) {
  const std::size_t width = bvh.channel_count();
  if (width > 0) {
    // Each value takes at least one character and a separator, which bounds the frames that can
    // really follow whatever Frames: claims.
    const std::size_t most_frames = (remaining_bytes + 1) / (2 * width);
    bvh.motion.reserve(std::min(bvh.frame_count, most_frames) * width);
  }
  std::size_t frames_read = 0;
  std::vector<double> surplus;
  while (const std::optional<std::string_view> line = lines.next()) {
    if (is_blank_line(*line)) continue;
    const bool declared = frames_read < bvh.frame_count;
    surplus.clear();
    const std::size_t found = read_frame_line(*line, width, declared ? bvh.motion : surplus, lines);
    if (found != width) {
      throw lines.error(fmt::format("expected {} channel values, found {}", width, found));
    }
    ++(declared ? frames_read : bvh.surplus_frames);
  }
  if (frames_read < bvh.frame_count) {
    throw Error(lines.file(), std::max<std::size_t>(lines.line_number(), 1),
                fmt::format("truncated: Frames: declares {} frames but only {} follow",
                            bvh.frame_count, frames_read));
  }
}

// Where frame `index` begins in bvh.motion, checked against both the frame count and the data.
std::size_t frame_start(const Bvh& bvh, std::size_t index, std::size_t width) {
  if (index >= bvh.frame_count || (width > 0 && bvh.motion.size() / width <= index)) {
    throw Error(fmt::format("BVH frame {} out of range ({} frames)", index, bvh.frame_count));
  }
  return index * width;
}

// A name parse_bvh reads back as the same single token.
bool is_writable_name(const std::string& name) {
  return !name.empty() && std::none_of(name.begin(), name.end(), [](char c) {
    return is_blank(c) || is_brace(c) || c == '\n';
  });
}

bool all_finite(std::span<const double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

void check_joint_writable(const BvhJoint& joint, std::size_t first_channel,
                          const std::string& where) {
  const std::string owner = "joint " + in_quotes(joint.name);
  if (!is_writable_name(joint.name)) {
    throw Error(where, "joint name " + in_quotes(joint.name) + " is not a single word");
  }
  if (joint.channels.size() > 6) throw Error(where, owner + " has more than 6 channels");
  for (std::size_t i = 0; i < joint.channels.size(); ++i) {
    if (static_cast<std::size_t>(joint.channels[i]) >= kChannelNames.size() ||
        std::count(joint.channels.begin(), joint.channels.end(), joint.channels[i]) > 1) {
      throw Error(where, owner + " has an invalid or repeated channel");
    }
  }
  if (joint.first_channel != first_channel) {
    throw Error(where, fmt::format("{} has first_channel {} instead of {}", owner,
                                   joint.first_channel, first_channel));
  }
  if (!joint.offset.allFinite() || (joint.end_site && !joint.end_site->allFinite())) {
    throw Error(where, owner + " has a non-finite offset");
  }
}

// format_bvh refuses what parse_bvh would not read back identically.
void check_writable(const Bvh& bvh, const std::string& where) {
  if (bvh.joints.empty()) throw Error(where, "a BVH needs at least one joint");
  std::unordered_map<std::string_view, int> names;
  std::size_t column = 0;
  for (const BvhJoint& joint : bvh.joints) {
    check_joint_writable(joint, column, where);
    if (!names.emplace(joint.name, 0).second) {
      throw Error(where, "duplicate joint name " + in_quotes(joint.name));
    }
    column += joint.channels.size();
  }
  if (!(bvh.frame_time > 0) || !std::isfinite(bvh.frame_time)) {
    throw Error(where, "frame time " + format_double(bvh.frame_time) + " is not positive");
  }
  if (bvh.frame_count > 0 && column == 0) throw Error(where, "frames but no channels");
  if (bvh.motion.size() / std::max<std::size_t>(column, 1) != bvh.frame_count ||
      bvh.motion.size() % std::max<std::size_t>(column, 1) != 0) {
    throw Error(where, fmt::format("{} motion values do not make {} frames of {} channels",
                                   bvh.motion.size(), bvh.frame_count, column));
  }
  if (!all_finite(bvh.motion)) throw Error(where, "non-finite motion value");
}

void append_numbers(std::string& out, std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ' ';
    out += format_double(values[i]);
  }
}

void append_offset(std::string& out, const std::string& indent, const Eigen::Vector3d& offset) {
  out += indent + "OFFSET ";
  append_numbers(out, std::span<const double>(offset.data(), 3));
  out += '\n';
}

// One tab per nesting level, up to a limit far beyond real skeletons, so that the size of the
// text stays proportional to the hierarchy even for a chain of a million joints.
std::string indentation(std::size_t depth) {
  return std::string(std::min<std::size_t>(depth, 32), '\t');
}

void open_block(std::string& out, const Bvh& bvh, std::size_t index, std::size_t depth) {
  const BvhJoint& joint = bvh.joints[index];
  const std::string indent = indentation(depth);
  const std::string inner = indentation(depth + 1);
  out += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + '\n';
  out += indent + "{\n";
  append_offset(out, inner, joint.offset);
  out += fmt::format("{}CHANNELS {}", inner, joint.channels.size());
  for (const BvhChannel channel : joint.channels) {
    out += ' ';
    out += channel_name(channel);
  }
  out += '\n';
  if (joint.end_site) {
    out += inner + "End Site\n" + inner + "{\n";
    append_offset(out, indentation(depth + 2), *joint.end_site);
    out += inner + "}\n";
  }
}

// Writes the joints in vector order, closing blocks until the parent of the next joint is the
// innermost open one. This is only possible when the vector lists each joint's subtree right
// after it (the order parse_bvh produces); anything else is refused.
void append_hierarchy(std::string& out, const Bvh& bvh, const std::string& where) {
  out += "HIERARCHY\n";
  std::vector<int> open;
  auto close_block = [&] {
    open.pop_back();
    out += indentation(open.size()) + "}\n";
  };
  for (std::size_t i = 0; i < bvh.joints.size(); ++i) {
    const int parent = bvh.joints[i].parent;
    if (parent >= static_cast<int>(i) || parent < -1) {
      throw Error(where, "joint " + in_quotes(bvh.joints[i].name) + " has an invalid parent");
    }
    while (!open.empty() && open.back() != parent) close_block();
    if (parent != -1 && open.empty()) {
      throw Error(where, "joint " + in_quotes(bvh.joints[i].name) +
                             " does not follow its parent's subtree");
    }
    open_block(out, bvh, i, open.size());
    open.push_back(static_cast<int>(i));
  }
  while (!open.empty()) close_block();
}

void append_motion(std::string& out, const Bvh& bvh) {
  out += fmt::format("MOTION\nFrames: {}\n", bvh.frame_count);
  out += "Frame Time: " + format_double(bvh.frame_time) + '\n';
  for (std::size_t f = 0; f < bvh.frame_count; ++f) {
    append_numbers(out, bvh.frame(f));
    out += '\n';
  }
}

std::string format_bvh_for(const Bvh& bvh, const std::string& where) {
  check_writable(bvh, where);
  std::string out;
  append_hierarchy(out, bvh, where);
  append_motion(out, bvh);
  return out;
}

}  // namespace

std::string_view channel_name(BvhChannel channel) {
  return kChannelNames.at(static_cast<std::size_t>(channel));
}

std::size_t Bvh::channel_count() const {
  std::size_t count = 0;
  for (const BvhJoint& joint : joints) count += joint.channels.size();
  return count;
}

std::span<const double> Bvh::frame(std::size_t index) const {
  const std::size_t width = channel_count();
  return {motion.data() + frame_start(*this, index, width), width};
}

std::span<double> Bvh::frame(std::size_t index) {
  const std::size_t width = channel_count();
  return {motion.data() + frame_start(*this, index, width), width};
}

std::optional<int> Bvh::find_joint(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

Bvh parse_bvh(std::string_view text, const std::string& file) {
  TextLines lines(text, file);
  Tokens tokens(lines);
  Bvh bvh;
  bvh.joints = HierarchyParser(tokens).parse();
  assign_channel_columns(bvh.joints);
  read_motion_header(tokens, bvh);
  const std::string_view rest = tokens.rest_of_line();
  const std::size_t consumed = static_cast<std::size_t>(rest.data() + rest.size() - text.data());
  read_frames(lines, text.size() - std::min(consumed, text.size()), bvh);
  return bvh;
}

Bvh read_bvh(const std::filesystem::path& path) {
  return parse_bvh(read_file(path), path.string());
}

std::string format_bvh(const Bvh& bvh) { return format_bvh_for(bvh, "format_bvh"); }

void write_bvh(const std::filesystem::path& path, const Bvh& bvh) {
  write_file(path, format_bvh_for(bvh, path.string()));
}

}  // namespace lasyn
