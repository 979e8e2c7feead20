#pragma once

// Reading RFC 4180 CSV files (the counterpart of csv_field.hpp): a header line naming the
// columns, then records of exactly as many fields. Quoted fields may hold commas, doubled
// quotes and line breaks; lines may end in LF or CRLF. Errors name the file and the line.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"

namespace lasyn {

class CsvTable {
 public:
  // Throws Error for an empty file, a duplicate or empty column name, an unterminated quote,
  // text after a closing quote, or a record with the wrong number of fields.
  CsvTable(std::string_view text, std::string file);

  const std::string& file() const { return file_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return rows_.size(); }
  // The column's index, or nullopt when the file has no such column.
  std::optional<std::size_t> find(std::string_view column) const;
  // The column's index; Error naming the file when it is missing.
  std::size_t require(std::string_view column) const;
  const std::string& at(std::size_t row, std::size_t column) const {
    return rows_[row].fields[column];
  }
  const std::string& text(std::size_t row, std::string_view column) const {
    return at(row, require(column));
  }
  // "nan" and empty fields read as NaN; anything else that is not a number is an Error.
  double number(std::size_t row, std::string_view column) const;
  // An Error located at the line on which `row` begins.
  Error error(std::size_t row, const std::string& message) const {
    return Error(file_, rows_[row].line, message);
  }

 private:
  struct Record {
    std::size_t line = 0;
    std::vector<std::string> fields;
  };
  std::string file_;
  std::vector<std::string> columns_;
  std::vector<Record> rows_;
};

}  // namespace lasyn
