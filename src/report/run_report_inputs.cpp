#include "report/run_report_inputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

void require(const fs::path& path) {
  if (!fs::is_regular_file(path))
    throw Error(path.string(), "missing: the run report needs this file");
}

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> fields(1);
  for (const char c : line) {
    if (c == ',')
      fields.emplace_back();
    else if (c != '\r')
      fields.back() += c;
  }
  return fields;
}

}  // namespace

std::string read_required_text(const fs::path& path) {
  require(path);
  return read_file(path);
}

std::optional<std::string> read_optional_text(const fs::path& path) {
  if (!fs::is_regular_file(path)) return std::nullopt;
  return read_file(path);
}

CsvTable::CsvTable(const fs::path& path) : path_(path) {
  require(path);
  const std::string content = read_file(path);
  TextLines lines(content, path.string());
  const std::optional<std::string_view> header = lines.next();
  if (!header || header->empty()) throw lines.error("no header line");
  header_ = split_fields(*header);
  while (const std::optional<std::string_view> line = lines.next()) {
    if (line->empty()) continue;
    rows_.push_back(split_fields(*line));
    if (rows_.back().size() != header_.size()) {
      throw lines.error(
          fmt::format("{} fields where the header has {}", rows_.back().size(), header_.size()));
    }
    row_lines_.push_back(lines.line_number());
  }
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t c = 0; c < header_.size(); ++c)
    if (header_[c] == name) return c;
  throw Error(path_.string(), 1, "no column " + name);
}

const std::string& CsvTable::text(std::size_t row, const std::string& name) const {
  return rows_.at(row)[column(name)];
}

double CsvTable::number(std::size_t row, const std::string& name) const {
  const std::string& field = text(row, name);
  if (field.empty() || field == "nan" || field == "-nan")
    return std::numeric_limits<double>::quiet_NaN();
  const std::optional<double> value = parse_finite_double(field);
  if (!value)
    throw Error(path_.string(), row_lines_.at(row),
                name + ": " + quoted_token(field) + " is not a number");
  return *value;
}

}  // namespace lasyn
