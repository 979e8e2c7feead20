#include "report/run_report_inputs.hpp"

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"
#include "formats/json_document.hpp"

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

nlohmann::json read_required_json(const fs::path& path) {
  require(path);
  return parse_json_document(read_file(path), path.string());
}

std::string read_required_text(const fs::path& path) {
  require(path);
  return read_file(path);
}

std::optional<std::string> read_optional_text(const fs::path& path) {
  if (!fs::is_regular_file(path)) return std::nullopt;
  return read_file(path);
}

bool JsonFields::has(const std::string& pointer) const {
  return document_.contains(nlohmann::json::json_pointer(pointer));
}

const nlohmann::json& JsonFields::at(const std::string& pointer) const {
  if (!has(pointer)) fail(pointer, "missing");
  return document_.at(nlohmann::json::json_pointer(pointer));
}

double JsonFields::number_at(const std::string& pointer) const {
  const nlohmann::json& value = at(pointer);
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!value.is_number()) fail(pointer, "expected a number");
  return value.get<double>();
}

std::string JsonFields::text_at(const std::string& pointer) const {
  const nlohmann::json& value = at(pointer);
  if (!value.is_string()) fail(pointer, "expected a string");
  return value.get<std::string>();
}

std::vector<double> JsonFields::numbers_at(const std::string& pointer) const {
  const nlohmann::json& value = at(pointer);
  if (!value.is_array()) fail(pointer, "expected an array");
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i)
    out.push_back(number_at(pointer + "/" + std::to_string(i)));
  return out;
}

std::vector<std::string> JsonFields::texts_at(const std::string& pointer) const {
  const nlohmann::json& value = at(pointer);
  if (!value.is_array()) fail(pointer, "expected an array");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < value.size(); ++i)
    out.push_back(text_at(pointer + "/" + std::to_string(i)));
  return out;
}

void JsonFields::fail(const std::string& pointer, const std::string& message) const {
  throw Error(file_.string(), pointer + ": " + message);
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
      throw lines.error(std::to_string(rows_.back().size()) + " fields where the header has " +
                        std::to_string(header_.size()));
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
