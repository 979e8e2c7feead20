#include "core/csv_table.hpp"

#include <algorithm>
#include <limits>
#include <set>

#include "core/text_lines.hpp"

namespace lasyn {

namespace {

// Reads records one at a time, counting lines (a quoted line break starts a new line too).
class CsvReader {
 public:
  CsvReader(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  bool done() const { return pos_ >= text_.size(); }
  std::size_t line() const { return line_; }

  std::vector<std::string> record() {
    std::vector<std::string> fields(1);
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n' || (c == '\r' && peek(1) == '\n')) {
        pos_ += c == '\r' ? 2 : 1;
        ++line_;
        return fields;
      }
      ++pos_;
      if (c == ',')
        fields.emplace_back();
      else if (c == '"' && fields.back().empty())  // a quote opens a field only at its start
        quoted(fields.back());
      else
        fields.back() += c;
    }
    return fields;
  }

 private:
  char peek(std::size_t ahead) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }

  // After the opening quote: up to the closing one, a doubled quote standing for one.
  void quoted(std::string& field) {
    const std::size_t opened_on = line_;
    while (pos_ < text_.size()) {
      const char c = text_[pos_++];
      if (c == '"') {
        if (pos_ < text_.size() && text_[pos_] == '"') {
          field += '"';
          ++pos_;
          continue;
        }
        expect_separator();
        return;
      }
      if (c == '\n') ++line_;
      field += c;
    }
    throw Error(file_, opened_on, "a quoted field is not closed");
  }

  void expect_separator() {
    const char c = peek(0);
    if (pos_ < text_.size() && c != ',' && c != '\n' && !(c == '\r' && peek(1) == '\n'))
      throw Error(file_, line_, "text after a quoted field's closing quote");
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0, line_ = 1;
};

}  // namespace

CsvTable::CsvTable(std::string_view text, std::string file) : file_(std::move(file)) {
  CsvReader reader(text, file_);
  if (reader.done()) throw Error(file_, "empty file: no header line");
  columns_ = reader.record();
  std::set<std::string> seen;
  for (const auto& column : columns_) {
    if (column.empty()) throw Error(file_, 1, "an empty column name in the header");
    if (!seen.insert(column).second) throw Error(file_, 1, "column '" + column + "' twice");
  }
  while (!reader.done()) {
    Record record{reader.line(), reader.record()};
    const bool blank_line = record.fields.size() == 1 && record.fields[0].empty();
    if (blank_line) continue;  // as Python's csv and pandas skip them
    if (record.fields.size() != columns_.size())
      throw Error(file_, record.line,
                  std::to_string(record.fields.size()) + " fields where the header has " +
                      std::to_string(columns_.size()));
    rows_.push_back(std::move(record));
  }
}

std::optional<std::size_t> CsvTable::find(std::string_view column) const {
  const auto it = std::find(columns_.begin(), columns_.end(), column);
  if (it == columns_.end()) return std::nullopt;
  return std::size_t(it - columns_.begin());
}

std::size_t CsvTable::require(std::string_view column) const {
  if (auto index = find(column)) return *index;
  throw Error(file_, "no column '" + std::string(column) + "'");
}

double CsvTable::number(std::size_t row, std::string_view column) const {
  const std::string& field = text(row, column);
  if (field.empty() || field == "nan" || field == "-nan")
    return std::numeric_limits<double>::quiet_NaN();
  if (const auto value = parse_finite_double(field)) return *value;
  throw error(row, std::string(column) + ": " + quoted_token(field) + " is not a number");
}

}  // namespace lasyn
