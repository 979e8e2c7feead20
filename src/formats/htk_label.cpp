#include "formats/htk_label.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"

namespace lasyn {
namespace {

// Enough to tell a valid line (at most 4 fields) from one with auxiliary levels.
constexpr std::size_t kMaxFieldsSeen = 5;

bool is_decimal_integer(std::string_view token) {
  if (!token.empty() && (token[0] == '-' || token[0] == '+')) token.remove_prefix(1);
  return !token.empty() &&
         std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::int64_t parse_time(std::string_view token, const char* what, const TextLines& lines) {
  const auto value = parse_int64(token);
  if (value && *value >= 0) return *value;
  const std::string subject = std::string(what) + " time " + quoted_token(token);
  if (value) throw lines.error(subject + " is negative");
  if (is_decimal_integer(token)) throw lines.error(subject + " does not fit in 64 bits");
  throw lines.error(subject + " is not an integer (HTK times are whole 100 ns units)");
}

// Why `label` cannot follow a label ending at `previous_end` (0 before the first label, whose
// start is known to be non-negative); empty when it can.
std::string order_problem(const Label& label, std::int64_t previous_end) {
  if (label.end <= label.start) {
    return fmt::format("end time {} is not after start time {}", label.end, label.start);
  }
  if (label.start < previous_end) {
    return fmt::format(
        "label starts at {}, before the previous label ends at {} (labels must be sorted and "
        "must not overlap)",
        label.start, previous_end);
  }
  return {};
}

void reject_unsupported_structure(std::string_view only_field, const TextLines& lines) {
  if (only_field == "///") {
    throw lines.error("'///' separates alternative transcriptions, which are not supported");
  }
  if (only_field == "." || only_field == "#!MLF!#") {
    throw lines.error("'" + std::string(only_field) +
                      "' belongs to a master label file, which is not supported "
                      "(give one label file per recording)");
  }
}

Label parse_label_line(std::string_view line, const TextLines& lines) {
  std::array<std::string_view, kMaxFieldsSeen> fields;
  std::size_t count = 0;
  while (count < kMaxFieldsSeen) {
    const std::string_view token = next_token(line);
    if (token.empty()) break;
    fields[count++] = token;
  }
  if (count == 1) reject_unsupported_structure(fields[0], lines);
  if (count == kMaxFieldsSeen) {
    throw lines.error("more than 4 fields: auxiliary label levels are not supported");
  }
  Label label;
  label.start = parse_time(fields[0], "start", lines);
  if (count < 2) throw lines.error("missing end time and label name");
  label.end = parse_time(fields[1], "end", lines);
  if (count < 3) throw lines.error("missing label name");
  label.name = std::string(fields[2]);
  if (count == 4) {
    label.score = parse_finite_double(fields[3]);
    if (!label.score) {
      throw lines.error("fourth field " + quoted_token(fields[3]) +
                        " is not a finite score (auxiliary label levels are not supported)");
    }
  }
  return label;
}

bool has_whitespace(std::string_view name) {
  return name.find_first_of(" \t\n\r\v\f") != std::string_view::npos;
}

// Why `label` cannot be written so that it reads back; empty when it can.
std::string format_problem(const Label& label, std::int64_t previous_end) {
  if (label.start < 0) return fmt::format("start time {} is negative", label.start);
  if (label.name.empty()) return "the name is empty";
  if (has_whitespace(label.name)) return "the name '" + label.name + "' contains whitespace";
  if (label.score && !std::isfinite(*label.score)) return "the score is not finite";
  return order_problem(label, previous_end);
}

std::string format_checked(const std::vector<Label>& labels, const std::string& where) {
  if (labels.empty()) throw Error(where, "no labels to write");
  std::string text;
  std::int64_t previous_end = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const Label& label = labels[i];
    if (const std::string problem = format_problem(label, previous_end); !problem.empty()) {
      throw Error(where, fmt::format("label {}: {}", i + 1, problem));
    }
    text += fmt::format("{} {} ", label.start, label.end);
    text += label.name;
    if (label.score) {
      text += ' ';
      text += format_double(*label.score);
    }
    text += '\n';
    previous_end = label.end;
  }
  return text;
}

}  // namespace

std::vector<Label> parse_labels(std::string_view text, const std::string& file) {
  TextLines lines(text, file);
  std::vector<Label> labels;
  while (const auto line = lines.next()) {
    std::string_view probe = *line;
    if (next_token(probe).empty()) continue;
    Label label = parse_label_line(*line, lines);
    const std::int64_t previous_end = labels.empty() ? 0 : labels.back().end;
    if (const std::string problem = order_problem(label, previous_end); !problem.empty()) {
      throw lines.error(problem);
    }
    labels.push_back(std::move(label));
  }
  if (labels.empty()) throw Error(file, "no labels (the file is empty or blank)");
  return labels;
}

std::vector<Label> read_labels(const std::filesystem::path& path) {
  return parse_labels(read_file(path), path.string());
}

std::string format_labels(const std::vector<Label>& labels) {
  return format_checked(labels, "labels");
}

void write_labels(const std::filesystem::path& path, const std::vector<Label>& labels) {
  write_file(path, format_checked(labels, path.string()));
}

void check_labels_within(const std::vector<Label>& labels, std::int64_t duration,
                         std::int64_t tolerance, const std::string& file) {
  if (duration < 0 || tolerance < 0) {
    throw Error(file, fmt::format("negative duration {} or tolerance {}", duration, tolerance));
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const Label& label = labels[i];
    // end >= 0 and duration >= 0, so the difference cannot overflow.
    if (label.end > duration && label.end - duration > tolerance) {
      throw Error(file,
                  fmt::format("label {} ('{}') ends at {} ({} s), beyond the duration {} "
                              "({} s) by more than {} ({} s)",
                              i + 1, label.name, label.end, format_double(to_seconds(label.end)),
                              duration, format_double(to_seconds(duration)), tolerance,
                              format_double(to_seconds(tolerance))));
    }
  }
}

std::int64_t to_htk_units(double seconds) {
  const double units = seconds * static_cast<double>(kHtkUnitsPerSecond);
  // 9.2e18 stays below 2^63 with room for rounding.
  if (!std::isfinite(units) || std::fabs(units) >= 9.2e18) {
    throw Error("time " + format_double(seconds) + " s does not fit in HTK units");
  }
  return std::llround(units);
}

double to_seconds(std::int64_t units) {
  return static_cast<double>(units) / static_cast<double>(kHtkUnitsPerSecond);
}

}  // namespace lasyn
