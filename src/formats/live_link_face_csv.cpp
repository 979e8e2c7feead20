#include "formats/live_link_face_csv.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "core/csv_table.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"

namespace lasyn {
namespace {

constexpr int kValueCount = static_cast<int>(kLiveLinkShapeCount + kLiveLinkAngleCount);
constexpr int kMaxTimecodeFrame = 999;

void check_rate(LiveLinkFrameRate rate, const std::string& file) {
  if (rate.numerator <= 0 || rate.denominator <= 0) {
    throw Error(file,
                fmt::format("frame rate {}/{} is not positive", rate.numerator, rate.denominator));
  }
}

std::string header_line() {
  std::string line = "Timecode,BlendShapeCount";
  for (const std::string_view name : kLiveLinkShapeNames) line += fmt::format(",{}", name);
  for (const std::string_view name : kLiveLinkAngleNames) line += fmt::format(",{}", name);
  return line + '\n';
}

void append_value(std::string& line, double value, std::size_t frame, std::string_view column,
                  const std::string& file) {
  if (!std::isfinite(value)) {
    throw Error(file, fmt::format("frame {}: {} is not finite", frame, column));
  }
  line += ',';
  line += format_double(value);
}

std::string frame_line(const LiveLinkFaceFrame& frame, std::size_t index, LiveLinkFrameRate rate,
                       const std::string& file) {
  std::string line =
      format_live_link_timecode(live_link_timecode(static_cast<std::int64_t>(index), rate));
  line += fmt::format(",{}", kValueCount);
  for (std::size_t i = 0; i < kLiveLinkShapeCount; ++i) {
    append_value(line, frame.shapes[i], index, kLiveLinkShapeNames[i], file);
  }
  for (std::size_t i = 0; i < kLiveLinkAngleCount; ++i) {
    append_value(line, frame.angles[i], index, kLiveLinkAngleNames[i], file);
  }
  return line + '\n';
}

// A run of 1 to `max_digits` decimal digits, consumed from the front of `rest`.
std::optional<std::int64_t> take_digits(std::string_view& rest, std::size_t max_digits) {
  std::size_t count = 0;
  while (count < rest.size() && rest[count] >= '0' && rest[count] <= '9') ++count;
  if (count == 0 || count > max_digits) return std::nullopt;
  std::int64_t value = 0;
  for (std::size_t i = 0; i < count; ++i) value = value * 10 + (rest[i] - '0');
  rest.remove_prefix(count);
  return value;
}

bool take(std::string_view& rest, char c) {
  if (rest.empty() || rest.front() != c) return false;
  rest.remove_prefix(1);
  return true;
}

// Thousandths of a frame from a decimal fraction of 1 to 3 digits (".5" is 500).
std::optional<int> take_fraction(std::string_view& rest) {
  const std::size_t digits = rest.size();
  const auto value = take_digits(rest, 3);
  if (!value) return std::nullopt;
  int thousandths = static_cast<int>(*value);
  for (std::size_t i = digits; i < 3; ++i) thousandths *= 10;
  return thousandths;
}

std::optional<LiveLinkTimecode> parse_timecode(std::string_view text) {
  LiveLinkTimecode timecode;
  const auto hours = take_digits(text, 9);
  if (!hours || !take(text, ':')) return std::nullopt;
  const auto minutes = take_digits(text, 2);
  if (!minutes || *minutes > 59 || !take(text, ':')) return std::nullopt;
  const auto seconds = take_digits(text, 2);
  if (!seconds || *seconds > 59 || !take(text, ':')) return std::nullopt;
  const auto frames = take_digits(text, 3);
  if (!frames) return std::nullopt;
  timecode.hours = *hours;
  timecode.minutes = static_cast<int>(*minutes);
  timecode.seconds = static_cast<int>(*seconds);
  timecode.frames = static_cast<int>(*frames);
  if (take(text, '.')) {
    const auto thousandths = take_fraction(text);
    if (!thousandths) return std::nullopt;
    timecode.thousandths = *thousandths;
  }
  if (!text.empty()) return std::nullopt;
  return timecode;
}

// Where each value of a frame is in the file's columns.
struct ColumnLayout {
  std::size_t timecode = 0;
  std::optional<std::size_t> count;
  std::array<std::size_t, kLiveLinkShapeCount> shapes{};
  std::array<std::size_t, kLiveLinkAngleCount> angles{};
};

std::size_t required_column(const CsvTable& table, std::string_view name) {
  if (const auto index = table.find(name)) return *index;
  throw Error(table.file(), 1, fmt::format("no column {}", name));
}

ColumnLayout find_columns(const CsvTable& table) {
  ColumnLayout layout;
  layout.timecode = required_column(table, "Timecode");
  layout.count = table.find("BlendShapeCount");
  for (std::size_t i = 0; i < kLiveLinkShapeCount; ++i) {
    layout.shapes[i] = required_column(table, kLiveLinkShapeNames[i]);
  }
  for (std::size_t i = 0; i < kLiveLinkAngleCount; ++i) {
    layout.angles[i] = required_column(table, kLiveLinkAngleNames[i]);
  }
  return layout;
}

Error column_error(const CsvTable& table, std::size_t row, std::size_t column,
                   const std::string& message) {
  return table.error(
      row, fmt::format("column {} ({}): {}", column + 1, table.columns()[column], message));
}

double value_at(const CsvTable& table, std::size_t row, std::size_t column) {
  const std::string& field = table.at(row, column);
  if (const auto value = parse_finite_double(field)) return *value;
  throw column_error(table, row, column, quoted_token(field) + " is not a finite number");
}

LiveLinkTimecode timecode_at(const CsvTable& table, std::size_t row, std::size_t column) {
  const std::string& field = table.at(row, column);
  if (const auto timecode = parse_timecode(field)) return *timecode;
  throw column_error(table, row, column,
                     quoted_token(field) + " is not a timecode HH:MM:SS:FF.fff");
}

void check_count(const CsvTable& table, std::size_t row, std::size_t column) {
  const std::string& field = table.at(row, column);
  const auto count = parse_int64(field);
  if (!count || *count < 0) {
    throw column_error(table, row, column, quoted_token(field) + " is not a whole count");
  }
}

}  // namespace

LiveLinkTimecode live_link_timecode(std::int64_t frame, LiveLinkFrameRate rate) {
  check_rate(rate, "Live Link Face timecode");
  if (frame < 0) throw Error(fmt::format("Live Link Face timecode: frame {} is negative", frame));
  // t = frame * den / num seconds; `remainder` is t's part past the whole second in units of
  // 1 / num s, so that the frames into the second are remainder / den, all in whole numbers.
  const std::int64_t ticks = frame * rate.denominator;
  const std::int64_t whole_seconds = ticks / rate.numerator;
  const std::int64_t remainder = ticks % rate.numerator;
  LiveLinkTimecode timecode;
  timecode.hours = whole_seconds / 3600;
  timecode.minutes = static_cast<int>(whole_seconds / 60 % 60);
  timecode.seconds = static_cast<int>(whole_seconds % 60);
  timecode.frames = static_cast<int>(remainder / rate.denominator);
  timecode.thousandths = static_cast<int>(remainder % rate.denominator * 1000 / rate.denominator);
  return timecode;
}

std::string format_live_link_timecode(const LiveLinkTimecode& timecode) {
  return fmt::format("{:02}:{:02}:{:02}:{:02}.{:03}", timecode.hours, timecode.minutes,
                     timecode.seconds, timecode.frames, timecode.thousandths);
}

std::string format_live_link_face_csv(const std::vector<LiveLinkFaceFrame>& frames,
                                      LiveLinkFrameRate rate, const std::string& file) {
  check_rate(rate, file);
  if (frames.empty()) throw Error(file, "no frames to write");
  // The last frame into a second is (num - 1) / den, and the reader takes up to 3 digits.
  if ((rate.numerator - 1) / rate.denominator > kMaxTimecodeFrame) {
    throw Error(file, fmt::format("frame rate {}/{} has more frames a second than a timecode "
                                  "holds ({})",
                                  rate.numerator, rate.denominator, kMaxTimecodeFrame + 1));
  }
  std::string text = header_line();
  for (std::size_t i = 0; i < frames.size(); ++i) text += frame_line(frames[i], i, rate, file);
  return text;
}

void write_live_link_face_csv(const std::filesystem::path& path,
                              const std::vector<LiveLinkFaceFrame>& frames,
                              LiveLinkFrameRate rate) {
  write_file(path, format_live_link_face_csv(frames, rate, path.string()));
}

LiveLinkFaceRecording parse_live_link_face_csv(std::string_view text, const std::string& file) {
  const CsvTable table(text, file);
  const ColumnLayout layout = find_columns(table);
  if (table.rows() == 0) throw Error(file, "no frames after the header");
  LiveLinkFaceRecording recording;
  recording.timecodes.reserve(table.rows());
  recording.frames.reserve(table.rows());
  for (std::size_t row = 0; row < table.rows(); ++row) {
    recording.timecodes.push_back(timecode_at(table, row, layout.timecode));
    if (layout.count) check_count(table, row, *layout.count);
    LiveLinkFaceFrame frame;
    for (std::size_t i = 0; i < kLiveLinkShapeCount; ++i) {
      frame.shapes[i] = value_at(table, row, layout.shapes[i]);
    }
    for (std::size_t i = 0; i < kLiveLinkAngleCount; ++i) {
      frame.angles[i] = value_at(table, row, layout.angles[i]);
    }
    recording.frames.push_back(frame);
  }
  return recording;
}

LiveLinkFaceRecording read_live_link_face_csv(const std::filesystem::path& path) {
  return parse_live_link_face_csv(read_file(path), path.string());
}

}  // namespace lasyn
