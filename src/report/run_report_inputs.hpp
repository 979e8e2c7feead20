#pragma once

// Reading the files of a finished run for its report, besides the JSON summaries that have
// their own readers in formats/. The report only reads: a required file that is missing, or a
// field that is not what its writer writes, is an Error naming the file (and the line), never a
// crash or a silently empty section.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lasyn {

// A required text file (an SVG figure), whole.
std::string read_required_text(const std::filesystem::path& path);
// An optional file: nothing when it does not exist.
std::optional<std::string> read_optional_text(const std::filesystem::path& path);

// A CSV file with a header line, as the stages write them (no quoting). Every row must have
// as many fields as the header.
class CsvTable {
 public:
  explicit CsvTable(const std::filesystem::path& path);

  std::size_t rows() const { return rows_.size(); }
  const std::string& text(std::size_t row, const std::string& column) const;
  // "nan" and empty fields read as NaN; anything else that is not a number is an Error.
  double number(std::size_t row, const std::string& column) const;

 private:
  std::size_t column(const std::string& name) const;

  std::filesystem::path path_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::size_t> row_lines_;  // the file line of each row, for errors
};

}  // namespace lasyn
