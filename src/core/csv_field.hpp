#pragma once

#include <string>
#include <vector>

namespace lasyn {

// RFC 4180: a field with a comma, a quote or a line break is quoted, its quotes doubled.
std::string csv_field(const std::string& text);

// The fields, each quoted as needed, joined by commas and ended by "\n" (not RFC 4180's CRLF:
// every CSV reader, Python's csv, pandas and R, takes either, and lasyn's files use "\n").
std::string csv_line(const std::vector<std::string>& fields);

}  // namespace lasyn
