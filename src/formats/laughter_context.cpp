#include "formats/laughter_context.hpp"

#include <fmt/format.h>

#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>

#include "core/error.hpp"
#include "core/text_lines.hpp"

namespace lasyn {
namespace {

constexpr std::string_view kNone = "x";
// Every character the format (and the question files built on it) gives a meaning to.
constexpr std::string_view kReserved = "^-+=@_/:&,{}\"*?";
// In the order they appear; field k lies between delimiter k-1 and delimiter k.
constexpr std::array<std::string_view, 13> kDelimiters = {
    "^", "-", "+", "=", "@", "_", "/A:", "_", "/B:", "_", "&", "/C:", "_"};
constexpr std::size_t kFields = kDelimiters.size() + 1;
// Keeps every count an int (and every name a sane length) whatever the input.
constexpr std::size_t kMaxLabels = 1'000'000;

std::string units_problem(const std::array<std::string, 5>& units) {
  static constexpr std::array<const char*, 5> kWhat = {"LL", "L", "C", "R", "RR"};
  for (std::size_t k = 0; k < units.size(); ++k) {
    if (units[k] == kNone && k != 2) continue;
    const std::string problem = unit_name_problem(units[k]);
    if (!problem.empty())
      return std::string(kWhat[k]) + " unit " + quoted_token(units[k]) + " " + problem;
  }
  return {};
}

// Why the fields cannot come from a transcription; empty when they can.
std::string context_problem(const FullContext& c) {
  std::string problem = units_problem(c.units);
  if (!problem.empty()) return problem;
  if (c.utterance_fw < 1 || c.utterance_bw < 1 ||
      std::int64_t{c.utterance_fw} + c.utterance_bw - 1 != c.utterance_units) {
    return "utterance positions U1 U2 do not agree with the unit count N1";
  }
  if (c.utterance_bouts < 0) return "negative bout count N2";
  if (!c.bout) return {};
  const BoutPlace& b = *c.bout;
  if (b.position_fw < 1 || b.position_bw < 1 ||
      std::int64_t{b.position_fw} + b.position_bw - 1 != b.bout_units) {
    return "bout positions P1 P2 do not agree with the bout size B3";
  }
  if (b.bout_fw < 1 || b.bout_bw < 1 ||
      std::int64_t{b.bout_fw} + b.bout_bw - 1 != c.utterance_bouts) {
    return "bout numbers B1 B2 do not agree with the bout count N2";
  }
  return {};
}

// Canonical decimal only ("0", "12"; not "012", "+1", "1e3"), so that names round-trip.
std::optional<int> parse_count(std::string_view field) {
  if (field.empty() || field.size() > 9 || (field.size() > 1 && field[0] == '0')) return {};
  int value = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size()) return {};
  return value;
}

std::array<std::string_view, kFields> split_fields(std::string_view name) {
  std::array<std::string_view, kFields> fields;
  std::size_t pos = 0;
  for (std::size_t k = 0; k < kDelimiters.size(); ++k) {
    const std::size_t found = name.find(kDelimiters[k], pos);
    if (found == std::string_view::npos) {
      throw Error(
          fmt::format("full-context name {}: expected '{}' after field {} (format "
                      "LL^L-C+R=RR@P1_P2/A:U1_U2/B:B1_B2&B3/C:N1_N2)",
                      quoted_token(name), kDelimiters[k], k + 1));
    }
    fields[k] = name.substr(pos, found - pos);
    pos = found + kDelimiters[k].size();
  }
  fields[kFields - 1] = name.substr(pos);
  return fields;
}

int count_field(std::string_view name, std::string_view field, const char* what) {
  const auto value = parse_count(field);
  if (!value) {
    throw Error("full-context name " + quoted_token(name) + ": " + what + " " +
                quoted_token(field) + " is not a count");
  }
  return *value;
}

std::optional<BoutPlace> parse_bout_place(std::string_view name,
                                          const std::array<std::string_view, kFields>& f) {
  const std::array<std::string_view, 5> fields = {f[5], f[6], f[9], f[10], f[11]};
  const bool pause = fields[0] == kNone;
  for (std::string_view field : fields) {
    if ((field == kNone) != pause) {
      throw Error("full-context name " + quoted_token(name) +
                  ": P1 P2 B1 B2 B3 must be all 'x' (a pause) or all counts");
    }
  }
  if (pause) return std::nullopt;
  return BoutPlace{count_field(name, f[5], "P1"), count_field(name, f[6], "P2"),
                   count_field(name, f[9], "B1"), count_field(name, f[10], "B2"),
                   count_field(name, f[11], "B3")};
}

void check_transcription(const std::vector<Label>& mono, const ContextOptions& options,
                         const std::string& file) {
  if (mono.empty()) throw Error(file, "empty transcription: no unit to give a context to");
  if (mono.size() > kMaxLabels) throw Error(file, "more than 1000000 labels");
  if (!std::isfinite(options.min_pause_seconds) || options.min_pause_seconds < 0) {
    throw Error(file, "minimum pause duration must be a finite number of seconds >= 0");
  }
  for (std::size_t i = 0; i < mono.size(); ++i) {
    const std::string problem = unit_name_problem(mono[i].name);
    if (!problem.empty())
      throw Error(file, i + 1, "unit " + quoted_token(mono[i].name) + " " + problem);
    if (mono[i].end < mono[i].start) throw Error(file, i + 1, "label ends before it starts");
  }
}

// [first, last) label ranges of the bouts of a checked transcription.
std::vector<std::pair<std::size_t, std::size_t>> find_bout_ranges(const std::vector<Label>& mono,
                                                                  const ContextOptions& options) {
  const auto min_pause = static_cast<std::uint64_t>(to_htk_units(options.min_pause_seconds));
  const auto named_pause = [&](const Label& l) { return options.pause_units.count(l.name) > 0; };
  const auto pause = [&](const Label& l) {
    // Unsigned so that no pair of int64 times can overflow (end >= start is checked).
    return named_pause(l) &&
           static_cast<std::uint64_t>(l.end) - static_cast<std::uint64_t>(l.start) >= min_pause;
  };
  std::vector<std::pair<std::size_t, std::size_t>> bouts;
  const std::size_t n = mono.size();
  for (std::size_t i = 0; i < n;) {
    if (pause(mono[i])) {
      ++i;
      continue;
    }
    std::size_t run_end = i;
    while (run_end < n && !pause(mono[run_end])) ++run_end;
    // Short pauses at the ends of a run touch only one bout unit: they are pauses, not bout.
    std::size_t first = i, last = run_end;
    while (first < last && named_pause(mono[first])) ++first;
    while (last > first && named_pause(mono[last - 1])) --last;
    if (first < last) bouts.emplace_back(first, last);
    i = run_end;
  }
  return bouts;
}

}  // namespace

std::string unit_name_problem(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name == kNone) return "is reserved: 'x' stands for no unit";
  for (char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte <= ' ' || byte == 0x7f) return "contains whitespace or a control character";
    if (kReserved.find(c) != std::string_view::npos) {
      return std::string("contains '") + c + "', which full-context names and questions reserve";
    }
  }
  return {};
}

std::vector<FullContext> full_contexts(const std::vector<Label>& mono,
                                       const ContextOptions& options, const std::string& file) {
  check_transcription(mono, options, file);
  const std::vector<std::pair<std::size_t, std::size_t>> bouts = find_bout_ranges(mono, options);
  const std::size_t n = mono.size();
  std::vector<FullContext> contexts(n);
  for (std::size_t i = 0; i < n; ++i) {
    FullContext& c = contexts[i];
    for (std::size_t k = 0; k < 5; ++k) {
      const std::size_t at = i + k;  // label index + 2
      c.units[k] = at >= 2 && at - 2 < n ? mono[at - 2].name : std::string(kNone);
    }
    c.utterance_fw = static_cast<int>(i + 1);
    c.utterance_bw = static_cast<int>(n - i);
    c.utterance_units = static_cast<int>(n);
    c.utterance_bouts = static_cast<int>(bouts.size());
  }
  for (std::size_t b = 0; b < bouts.size(); ++b) {
    const auto [first, last] = bouts[b];
    for (std::size_t j = first; j < last; ++j) {
      contexts[j].bout = BoutPlace{static_cast<int>(j - first + 1), static_cast<int>(last - j),
                                   static_cast<int>(b + 1), static_cast<int>(bouts.size() - b),
                                   static_cast<int>(last - first)};
    }
  }
  return contexts;
}

std::vector<std::string> full_context_names(const std::vector<Label>& mono,
                                            const ContextOptions& options,
                                            const std::string& file) {
  std::vector<std::string> names;
  for (const FullContext& c : full_contexts(mono, options, file)) {
    names.push_back(format_full_context(c));
  }
  return names;
}

std::vector<Label> full_context_labels(const std::vector<Label>& mono,
                                       const ContextOptions& options, const std::string& file) {
  const std::vector<std::string> names = full_context_names(mono, options, file);
  std::vector<Label> labels = mono;
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i].name = names[i];
  return labels;
}

std::string format_full_context(const FullContext& c) {
  const std::string problem = context_problem(c);
  if (!problem.empty())
    throw Error("full-context label of unit " + quoted_token(c.units[2]) + ": " + problem);
  const auto bout_field = [&](int BoutPlace::*field) {
    return c.bout ? std::to_string((*c.bout).*field) : std::string(kNone);
  };
  const std::array<std::string, kFields> fields = {c.units[0],
                                                   c.units[1],
                                                   c.units[2],
                                                   c.units[3],
                                                   c.units[4],
                                                   bout_field(&BoutPlace::position_fw),
                                                   bout_field(&BoutPlace::position_bw),
                                                   std::to_string(c.utterance_fw),
                                                   std::to_string(c.utterance_bw),
                                                   bout_field(&BoutPlace::bout_fw),
                                                   bout_field(&BoutPlace::bout_bw),
                                                   bout_field(&BoutPlace::bout_units),
                                                   std::to_string(c.utterance_units),
                                                   std::to_string(c.utterance_bouts)};
  std::string name = fields[0];
  for (std::size_t k = 0; k < kDelimiters.size(); ++k) {
    name.append(kDelimiters[k]);
    name.append(fields[k + 1]);
  }
  return name;
}

FullContext parse_full_context(std::string_view name) {
  const std::array<std::string_view, kFields> f = split_fields(name);
  FullContext c;
  for (std::size_t k = 0; k < 5; ++k) c.units[k] = std::string(f[k]);
  c.bout = parse_bout_place(name, f);
  c.utterance_fw = count_field(name, f[7], "U1");
  c.utterance_bw = count_field(name, f[8], "U2");
  c.utterance_units = count_field(name, f[12], "N1");
  c.utterance_bouts = count_field(name, f[13], "N2");
  const std::string problem = context_problem(c);
  if (!problem.empty()) throw Error("full-context name " + quoted_token(name) + ": " + problem);
  return c;
}

std::string context_unit(std::string_view full_context_name) {
  return parse_full_context(full_context_name).units[2];
}

}  // namespace lasyn
