#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

// HTK label files as HTS uses them: one segment per line, "start end name [score]", times in
// 100 ns units. The name is any token without whitespace, so HTS full-context labels
// ("x^y-sil+a=b@1_2/A:...") are names like any other. Only single-level, single-alternative
// transcriptions are supported: HTK's auxiliary levels, "///" alternatives and master label
// files are rejected with a message saying so.
inline constexpr std::int64_t kHtkUnitsPerSecond = 10'000'000;  // HTK times are in 100 ns units

struct Label {
  std::int64_t start = 0;
  std::int64_t end = 0;
  std::string name;
  std::optional<double> score;  // HVite alignments carry a log likelihood per segment

  friend bool operator==(const Label&, const Label&) = default;
};

// Labels must be sorted and must not overlap; gaps between them are allowed. `file` names the
// source in error messages ("FILE:LINE: ...").
std::vector<Label> parse_labels(std::string_view text, const std::string& file);
std::vector<Label> read_labels(const std::filesystem::path& path);

// "start end name[ score]" one per line, which parse_labels reads back to equal labels. Throws
// Error for labels that parse_labels would reject, so that no unreadable file is ever written.
std::string format_labels(const std::vector<Label>& labels);
void write_labels(const std::filesystem::path& path, const std::vector<Label>& labels);  // atomic

// Throws Error(file, ...) when a label lies beyond `duration` (100 ns units) by more than
// `tolerance`: labels and the recording they describe must agree in length.
void check_labels_within(const std::vector<Label>& labels, std::int64_t duration,
                         std::int64_t tolerance, const std::string& file);

// Seconds <-> HTK units, rounding to the nearest unit. to_htk_units throws Error for times that
// are not finite or do not fit in 64 bits.
std::int64_t to_htk_units(double seconds);
double to_seconds(std::int64_t units);

}  // namespace lasyn
