#include "formats/eigenresidual_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <optional>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"

namespace lasyn {
namespace {

// Far above any useful period (a second at 48 kHz and 1 Hz), low enough that a corrupt
// header cannot ask for absurd sizes.
constexpr double kMaxPeriod = 1e7;

// Why these fields cannot describe an eigenresidual of `length` values; empty when they can.
std::string header_problem(double sample_rate, double normalised_f0, std::size_t length) {
  if (!(std::isfinite(sample_rate) && sample_rate > 0)) {
    return "sample rate " + format_double(sample_rate) + " is not a positive number";
  }
  if (!(std::isfinite(normalised_f0) && normalised_f0 > 0)) {
    return "normalised F0 " + format_double(normalised_f0) + " is not a positive number";
  }
  const double period = std::round(sample_rate / normalised_f0);
  if (!(period >= 2 && period <= kMaxPeriod)) {
    return "sample rate / normalised F0 = " + format_double(sample_rate / normalised_f0) +
           " is not a period of 2 to 1e7 samples";
  }
  if (static_cast<double>(length) != 2 * period) {
    return fmt::format("length {} is not two periods of {} samples (sample rate / normalised F0)",
                       length, format_double(period));
  }
  return {};
}

struct Header {
  double sample_rate = 0, normalised_f0 = 0;
  std::size_t length = 0;
};

Header parse_header(std::optional<std::string_view> line, const TextLines& lines) {
  const std::string expected = "expected the header '" + std::string(kEigenresidualMagic) +
                               " SAMPLE_RATE NORMALISED_F0 LENGTH'";
  if (!line) throw Error(lines.file(), 1, "empty file, " + expected);
  std::string_view rest = *line;
  const std::string_view magic = next_token(rest);
  if (magic != kEigenresidualMagic) throw lines.error(expected + ", found " + quoted_token(magic));
  std::array<std::string_view, 3> fields;
  for (auto& field : fields) {
    field = next_token(rest);
    if (field.empty()) throw lines.error("header: " + expected);
  }
  if (!next_token(rest).empty()) throw lines.error("header: extra fields, " + expected);
  const auto rate = parse_finite_double(fields[0]);
  if (!rate)
    throw lines.error("sample rate " + quoted_token(fields[0]) + " is not a finite number");
  const auto f0 = parse_finite_double(fields[1]);
  if (!f0)
    throw lines.error("normalised F0 " + quoted_token(fields[1]) + " is not a finite number");
  const auto length = parse_int64(fields[2]);
  if (!length || *length < 0) {
    throw lines.error("length " + quoted_token(fields[2]) + " is not a non-negative integer");
  }
  Header header{*rate, *f0, static_cast<std::size_t>(*length)};
  if (const std::string problem = header_problem(*rate, *f0, header.length); !problem.empty()) {
    throw lines.error(problem);
  }
  return header;
}

double parse_value(std::string_view line, const TextLines& lines) {
  std::string_view rest = line;
  const std::string_view token = next_token(rest);
  if (token.empty()) throw lines.error("empty line, expected one value");
  if (!next_token(rest).empty()) throw lines.error("more than one value on the line");
  const auto value = parse_finite_double(token);
  if (!value) throw lines.error(quoted_token(token) + " is not a finite number");
  return *value;
}

}  // namespace

Eigenresidual parse_eigenresidual(std::string_view text, const std::string& file) {
  TextLines lines(text, file);
  const Header header = parse_header(lines.next(), lines);
  Eigenresidual result;
  result.sample_rate = header.sample_rate;
  result.normalised_f0 = header.normalised_f0;
  // The header alone does not prove the values are there: reserve no more than a typical voice.
  result.waveform.reserve(std::min<std::size_t>(header.length, 1 << 14));
  while (const auto line = lines.next()) {
    if (result.waveform.size() == header.length) {
      throw lines.error(fmt::format("more than the {} values the header announces", header.length));
    }
    result.waveform.push_back(parse_value(*line, lines));
  }
  if (result.waveform.size() < header.length) {
    throw lines.error(fmt::format("file ends after {} of {} values (truncated?)",
                                  result.waveform.size(), header.length));
  }
  return result;
}

Eigenresidual read_eigenresidual(const std::filesystem::path& path) {
  return parse_eigenresidual(read_file(path), path.string());
}

std::string format_eigenresidual(const Eigenresidual& eigenresidual) {
  const std::string problem = header_problem(eigenresidual.sample_rate, eigenresidual.normalised_f0,
                                             eigenresidual.waveform.size());
  if (!problem.empty()) throw Error("eigenresidual: " + problem);
  std::string text =
      fmt::format("{} {} {} {}\n", kEigenresidualMagic, format_double(eigenresidual.sample_rate),
                  format_double(eigenresidual.normalised_f0), eigenresidual.waveform.size());
  for (std::size_t i = 0; i < eigenresidual.waveform.size(); ++i) {
    const double value = eigenresidual.waveform[i];
    if (!std::isfinite(value)) {
      throw Error(fmt::format("eigenresidual: value {} is not finite", i));
    }
    fmt::format_to(std::back_inserter(text), "{:.9g}\n", value);
  }
  return text;
}

void write_eigenresidual(const std::filesystem::path& path, const Eigenresidual& eigenresidual) {
  write_file(path, format_eigenresidual(eigenresidual));
}

}  // namespace lasyn
